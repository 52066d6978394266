//! Small force laws that belong to no physics crate.

use dryfilm_core::{Body, BodyForce, BodyOut, Environment, Vec3};

/// The same force on every sphere, or a force per unit mass (gravity,
/// centrifugation, an applied field).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UniformForce {
    /// A force \[N\] on each sphere.
    Force(Vec3),
    /// An acceleration \[m/s²\]: force m·g on each sphere (potential −m g·x).
    Acceleration(Vec3),
}

impl BodyForce for UniformForce {
    #[inline]
    fn eval(&self, _pos: Vec3, b: &Body, _env: &Environment) -> BodyOut {
        let force = match *self {
            UniformForce::Force(f) => f,
            UniformForce::Acceleration(g) => b.mass * g,
        };
        BodyOut { force, torque: Vec3::ZERO }
    }
    fn energy(&self, pos: Vec3, b: &Body, _env: &Environment) -> Option<f64> {
        Some(-match *self {
            UniformForce::Force(f) => f.dot(pos),
            UniformForce::Acceleration(g) => b.mass * g.dot(pos),
        })
    }
}
