//! Particles stored as a structure of arrays with stable ids.

use crate::error::{check_positive, Error, Result};
use crate::material::Material;
use crate::Vec3;

/// Stable identifier of a particle: never changes when storage is reordered.
pub type ParticleId = u32;

/// Spheres as a structure of arrays.
///
/// Every array has the same length. Storage may be reordered (spatial
/// sorting by the neighbour grid); a particle is identified by its stable
/// [`ParticleId`]. Radii, masses and moments of inertia are per particle,
/// so polydisperse suspensions are allowed.
///
/// Units: positions \[m\], velocities \[m/s\], angular velocities \[rad/s\],
/// radii \[m\], masses \[kg\], moments of inertia \[kg m²\].
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Particles {
    pos: Vec<Vec3>,
    vel: Vec<Vec3>,
    omega: Vec<Vec3>,
    radius: Vec<f64>,
    mass: Vec<f64>,
    inertia: Vec<f64>,
    species: Vec<u16>,
    id: Vec<ParticleId>,
    next_id: ParticleId,
}

/// Mutable views of the kinematic state, with read-only views of the
/// constant properties, for integrators.
#[derive(Debug)]
pub struct KinematicsMut<'a> {
    /// Positions \[m\].
    pub pos: &'a mut [Vec3],
    /// Velocities \[m/s\].
    pub vel: &'a mut [Vec3],
    /// Angular velocities \[rad/s\].
    pub omega: &'a mut [Vec3],
    /// Radii \[m\].
    pub radius: &'a [f64],
    /// Masses \[kg\].
    pub mass: &'a [f64],
    /// Moments of inertia \[kg m²\].
    pub inertia: &'a [f64],
    /// Stable ids.
    pub id: &'a [ParticleId],
    /// Species (material index).
    pub species: &'a [u16],
}

impl Particles {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// An empty set with room for `n` particles.
    #[must_use]
    pub fn with_capacity(n: usize) -> Self {
        Self {
            pos: Vec::with_capacity(n),
            vel: Vec::with_capacity(n),
            omega: Vec::with_capacity(n),
            radius: Vec::with_capacity(n),
            mass: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
            species: Vec::with_capacity(n),
            id: Vec::with_capacity(n),
            next_id: 0,
        }
    }

    /// Adds a particle with explicit mass and moment of inertia; returns its id.
    ///
    /// Errors if radius, mass or inertia is not positive and finite, or the
    /// position/velocity is not finite.
    pub fn push(
        &mut self,
        pos: Vec3,
        vel: Vec3,
        radius: f64,
        mass: f64,
        inertia: f64,
        species: u16,
    ) -> Result<ParticleId> {
        check_positive("radius [m]", radius)?;
        check_positive("mass [kg]", mass)?;
        check_positive("inertia [kg m^2]", inertia)?;
        for (name, v) in [("position [m]", pos), ("velocity [m/s]", vel)] {
            if !v.is_finite() {
                return Err(Error::invalid(name, f64::NAN, "finite"));
            }
        }
        if self.next_id == ParticleId::MAX {
            return Err(Error::count(
                "particle ids handed out",
                self.next_id as usize,
                format!("< {} (ids exhausted)", ParticleId::MAX),
            ));
        }
        let id = self.next_id;
        self.next_id += 1;
        self.pos.push(pos);
        self.vel.push(vel);
        self.omega.push(Vec3::ZERO);
        self.radius.push(radius);
        self.mass.push(mass);
        self.inertia.push(inertia);
        self.species.push(species);
        self.id.push(id);
        Ok(id)
    }

    /// Adds a solid sphere of `material` at rest: m = ρ 4/3 π r³, I = 2/5 m r².
    pub fn push_sphere(&mut self, pos: Vec3, radius: f64, material: &Material, species: u16) -> Result<ParticleId> {
        check_positive("radius [m]", radius)?;
        let m = material.sphere_mass(radius);
        self.push(pos, Vec3::ZERO, radius, m, 0.4 * m * radius * radius, species)
    }

    /// Number of particles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    /// True when there are no particles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
    /// Positions \[m\].
    #[must_use]
    pub fn pos(&self) -> &[Vec3] {
        &self.pos
    }
    /// Velocities \[m/s\].
    #[must_use]
    pub fn vel(&self) -> &[Vec3] {
        &self.vel
    }
    /// Angular velocities \[rad/s\].
    #[must_use]
    pub fn omega(&self) -> &[Vec3] {
        &self.omega
    }
    /// Radii \[m\].
    #[must_use]
    pub fn radius(&self) -> &[f64] {
        &self.radius
    }
    /// Masses \[kg\].
    #[must_use]
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }
    /// Moments of inertia \[kg m²\].
    #[must_use]
    pub fn inertia(&self) -> &[f64] {
        &self.inertia
    }
    /// Species (material index) of each particle.
    #[must_use]
    pub fn species(&self) -> &[u16] {
        &self.species
    }
    /// Stable ids.
    #[must_use]
    pub fn ids(&self) -> &[ParticleId] {
        &self.id
    }
    /// Positions, mutable \[m\].
    pub fn pos_mut(&mut self) -> &mut [Vec3] {
        &mut self.pos
    }
    /// Velocities, mutable \[m/s\].
    pub fn vel_mut(&mut self) -> &mut [Vec3] {
        &mut self.vel
    }
    /// Angular velocities, mutable \[rad/s\].
    pub fn omega_mut(&mut self) -> &mut [Vec3] {
        &mut self.omega
    }
    /// The id the next pushed particle will get.
    #[must_use]
    pub fn next_id(&self) -> ParticleId {
        self.next_id
    }
    /// A 64-bit digest (FNV-1a over the little-endian bytes) of every
    /// position and velocity, in storage order: equal digests mean
    /// bit-identical kinematic states (to compare builds, thread counts or
    /// a resumed run with an uninterrupted one). Not a checksum for files.
    #[must_use]
    pub fn state_digest(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for v in self.pos.iter().chain(&self.vel) {
            for x in [v.x, v.y, v.z] {
                for b in x.to_bits().to_le_bytes() {
                    h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
        h
    }
    /// Largest radius \[m\] (0 when empty).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().copied().fold(0.0, f64::max)
    }
    /// Storage index of the particle with stable id `id` (O(N)).
    #[must_use]
    pub fn index_of(&self, id: ParticleId) -> Option<usize> {
        self.id.iter().position(|&x| x == id)
    }

    /// Split borrow for integrators: kinematics mutable, properties shared.
    pub fn kinematics_mut(&mut self) -> KinematicsMut<'_> {
        KinematicsMut {
            pos: &mut self.pos,
            vel: &mut self.vel,
            omega: &mut self.omega,
            radius: &self.radius,
            mass: &self.mass,
            inertia: &self.inertia,
            id: &self.id,
            species: &self.species,
        }
    }

    /// Reorders storage: new index `k` holds the particle that was at `order[k]`.
    ///
    /// Errors unless `order` is a permutation of `0..len`.
    pub fn permute(&mut self, order: &[usize]) -> Result<()> {
        let n = self.len();
        if order.len() != n {
            return Err(Error::count("order", order.len(), format!("= {n} (one index per particle)")));
        }
        let mut seen = vec![false; n];
        for &k in order {
            if k >= n || seen[k] {
                return Err(Error::invalid_value(
                    "order",
                    format!("index {k} (repeated or too large)"),
                    format!("a permutation of 0..{n}"),
                ));
            }
            seen[k] = true;
        }
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[usize]) {
            let nv: Vec<T> = order.iter().map(|&k| v[k]).collect();
            *v = nv;
        }
        apply(&mut self.pos, order);
        apply(&mut self.vel, order);
        apply(&mut self.omega, order);
        apply(&mut self.radius, order);
        apply(&mut self.mass, order);
        apply(&mut self.inertia, order);
        apply(&mut self.species, order);
        apply(&mut self.id, order);
        Ok(())
    }

    /// Total translational + rotational kinetic energy Σ ½mv² + ½Iω² \[J\].
    #[must_use]
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .map(|i| {
                0.5 * self.mass[i] * self.vel[i].length_squared()
                    + 0.5 * self.inertia[i] * self.omega[i].length_squared()
            })
            .sum()
    }

    /// Translational kinetic energy Σ ½mv² \[J\].
    #[must_use]
    pub fn kinetic_energy_translational(&self) -> f64 {
        (0..self.len()).map(|i| 0.5 * self.mass[i] * self.vel[i].length_squared()).sum()
    }

    /// Total linear momentum Σ m v \[kg m/s\].
    #[must_use]
    pub fn momentum(&self) -> Vec3 {
        (0..self.len()).map(|i| self.mass[i] * self.vel[i]).fold(Vec3::ZERO, |a, b| a + b)
    }

    /// Total angular momentum about the origin Σ (x × m v + I ω) \[kg m²/s\]
    /// (positions as stored, i.e. unwrapped only if the caller keeps them so).
    #[must_use]
    pub fn angular_momentum(&self) -> Vec3 {
        (0..self.len())
            .map(|i| self.pos[i].cross(self.mass[i] * self.vel[i]) + self.inertia[i] * self.omega[i])
            .fold(Vec3::ZERO, |a, b| a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn push_and_permute_keep_ids() {
        let mut p = Particles::new();
        let m = Material::silica();
        for k in 0..4 {
            p.push_sphere(Vec3::new(k as f64, 0.0, 0.0), 1.0 + k as f64, &m, 0).unwrap();
        }
        p.permute(&[3, 1, 0, 2]).unwrap();
        assert_eq!(p.ids(), &[3, 1, 0, 2]);
        assert_eq!(p.radius(), &[4.0, 2.0, 1.0, 3.0]);
        assert_eq!(p.index_of(0), Some(2));
        assert!(p.permute(&[0, 0, 1, 2]).is_err());
        assert!(p.push_sphere(Vec3::ZERO, -1.0, &m, 0).is_err());
        // I = 2/5 m r^2
        assert!((p.inertia()[2] - 0.4 * p.mass()[2] * 1.0).abs() < 1e-12 * p.inertia()[2]);
    }

    /// The digest is FNV-1a 64 (offset basis and prime of the published
    /// specification, Fowler–Noll–Vo) over the positions' then the
    /// velocities' bytes; one flipped bit of one velocity changes it.
    #[test]
    fn state_digest_is_fnv1a_of_the_kinematic_bytes() {
        // the specification's test vectors: "" and "a"
        fn fnv1a(bytes: &[u8]) -> u64 {
            bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
        }
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        let mut p = Particles::new();
        assert_eq!(p.state_digest(), fnv1a(b""));
        let m = Material::silica();
        p.push_sphere(Vec3::new(1e-8, 2e-8, 3e-8), 2.5e-8, &m, 0).unwrap();
        p.push_sphere(Vec3::new(-4e-8, 5e-8, 6e-8), 2.5e-8, &m, 0).unwrap();
        p.vel_mut()[1] = Vec3::new(0.1, -0.2, 0.3);
        let mut bytes = Vec::new();
        for v in p.pos().iter().chain(p.vel()) {
            for x in [v.x, v.y, v.z] {
                bytes.extend_from_slice(&x.to_le_bytes());
            }
        }
        assert_eq!(p.state_digest(), fnv1a(&bytes));
        let before = p.state_digest();
        p.vel_mut()[1].z = f64::from_bits(p.vel()[1].z.to_bits() ^ 1);
        assert_ne!(p.state_digest(), before);
    }
}
