//! The contact laws: [`HertzMindlin`] (sphere–sphere) and
//! [`HertzMindlinWall`] (sphere–substrate), sharing one kernel.

use crate::error::ContactError;
use crate::formulas::{self, damping_ratio, DAMPING_PREFACTOR};
use dryfilm_core::{BodyOut, Material, PairForce, PairGeom, PairOut, Vec3, WallForce, WallGeom};

/// How the tangential spring responds to a change of the normal overlap
/// (the Mindlin stiffness k_t = 8 G* √(R* δ) changes with δ).
///
/// * [`EnergyConserving`](Self::EnergyConserving) (default): the stored
///   elastic energy ½ k_t |ξ|² is unchanged by normal motion, i.e. the
///   displacement is rescaled by √(k_t,old / k_t,new) when δ changes. The
///   history holds h = √k_t ξ \[√(N m)\]; it grows by √k_t u_t dt and the force
///   is F_t = −√k_t h − η_t u_t (= −k_t ξ − η_t u_t). No energy is created
///   by loading or unloading a tangentially strained contact.
/// * [`Displacement`](Self::Displacement): DESIGN §4 literally, as LAMMPS
///   `tangential mindlin`: the history is the displacement ξ \[m\], which grows
///   by u_t dt only, and F_t = −k_t ξ − η_t u_t. Because k_t rises while the
///   contact is loaded at fixed ξ and falls while it is unloaded, the spring
///   does work ∫ ½ (dk_t/dt) |ξ|² dt that can be positive: an elastic
///   (e = 1) oblique impact with spin can leave with more kinetic energy than
///   it came with (measured up to ~0.5 %, docs/physics.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TangentialModel {
    /// Stored spring energy kept when δ changes (history √k_t ξ).
    #[default]
    EnergyConserving,
    /// Spring displacement kept when δ changes (history ξ), LAMMPS `mindlin`.
    Displacement,
}

/// One contact as the kernel sees it.
#[derive(Debug, Clone, Copy)]
struct Contact {
    /// R* \[m\].
    r_eff: f64,
    /// m* \[kg\].
    m_eff: f64,
    /// Overlap δ > 0 \[m\].
    delta: f64,
    /// Unit normal from i towards the other body.
    n: Vec3,
    /// Velocity of i's contact point relative to the other body's \[m/s\].
    u: Vec3,
}

/// Material and friction parameters shared by the two laws.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Params {
    /// E* \[Pa\].
    e_eff: f64,
    /// G* \[Pa\].
    g_eff: f64,
    /// e \[-\].
    restitution: f64,
    /// β \[-\].
    beta: f64,
    /// μ \[-\].
    friction: f64,
    /// Clamp the total normal force at zero.
    no_attraction: bool,
    /// Tangential spring variant.
    tangential: TangentialModel,
}

impl Params {
    fn new(e_eff: f64, g_eff: f64, restitution: f64, friction: f64) -> Result<Self, ContactError> {
        if !(e_eff > 0.0 && e_eff.is_finite()) {
            return Err(ContactError::EffectiveModulus { value: e_eff });
        }
        if !(g_eff > 0.0 && g_eff.is_finite()) {
            return Err(ContactError::EffectiveShearModulus { value: g_eff });
        }
        if !(restitution > 0.0 && restitution <= 1.0) {
            return Err(ContactError::Restitution { value: restitution });
        }
        if !(friction >= 0.0 && friction.is_finite()) {
            return Err(ContactError::Friction { value: friction });
        }
        Ok(Self {
            e_eff,
            g_eff,
            restitution,
            beta: damping_ratio(restitution),
            friction,
            no_attraction: true,
            tangential: TangentialModel::EnergyConserving,
        })
    }

    /// Force on body i of the contact `c`. Advances the spring `xi` by `dt`
    /// \[s\] (untouched at dt = 0). Returns the total force on i \[N\] and its
    /// tangential part \[N\].
    #[inline]
    fn force(&self, c: &Contact, xi: &mut Vec3, dt: f64) -> (Vec3, Vec3) {
        let Contact { r_eff, m_eff, delta, n, u } = *c;
        // contact radius a = √(R* δ); √R* δ^{3/2} = a δ
        let a = (r_eff * delta).sqrt();
        let s_n = 2.0 * self.e_eff * a;
        let k_t = 8.0 * self.g_eff * a;
        let eta_n = DAMPING_PREFACTOR * self.beta * (s_n * m_eff).sqrt();
        let eta_t = DAMPING_PREFACTOR * self.beta * (k_t * m_eff).sqrt();

        // normal: repulsion along −n on i; u_n > 0 while approaching
        let u_n = u.dot(n);
        let mut f_n = 4.0 / 3.0 * self.e_eff * a * delta + eta_n * u_n;
        if self.no_attraction && f_n < 0.0 {
            f_n = 0.0;
        }

        // tangential spring: rotate into the current tangent plane, keep |h|
        let u_t = u - u_n * n;
        let mut s = *xi;
        let s2 = s.length_squared();
        if s2 > 0.0 {
            let p = s - s.dot(n) * n;
            let p2 = p.length_squared();
            s = if p2 > 0.0 { p * (s2 / p2).sqrt() } else { Vec3::ZERO };
        }
        // h = w ξ with w = 1 (displacement) or √k_t (energy conserving)
        let w = match self.tangential {
            TangentialModel::Displacement => 1.0,
            TangentialModel::EnergyConserving => k_t.sqrt(),
        };
        let mut f_t;
        if k_t > 0.0 {
            s += (w * dt) * u_t;
            f_t = -(k_t / w) * s - eta_t * u_t;
            // Coulomb: |F_t| ≤ μ |F_n|; on slip truncate the spring (LAMMPS style)
            let cap = self.friction * f_n.abs();
            let ft2 = f_t.length_squared();
            if ft2 > cap * cap {
                f_t *= cap / ft2.sqrt();
                s = -(f_t + eta_t * u_t) * (w / k_t);
            }
        } else {
            // R* δ underflowed: no tangential stiffness
            f_t = Vec3::ZERO;
            s = Vec3::ZERO;
        }
        if dt > 0.0 {
            *xi = s;
        }
        (-f_n * n + f_t, f_t)
    }
}

/// Hertz–Mindlin sphere–sphere contact with Voigt damping and Coulomb
/// friction (a [`PairForce`] with a tangential-spring history).
///
/// With overlap δ = −gap > 0, R* = r_i r_j/(r_i + r_j), m* = m_i m_j/(m_i + m_j),
/// contact radius a = √(R* δ) and n the unit vector from i to j:
///
/// * normal force on i: F_n = −[(4/3) E* √R* δ^{3/2} + η_n u_n] n, with
///   η_n = 2√(5/6) β √(S_n m*), S_n = 2 E* a, β = −ln e/√(ln²e + π²), and
///   u_n = u·n > 0 while approaching; clamped at zero (never attractive)
///   unless [`with_no_attraction(false)`](Self::with_no_attraction);
/// * tangential force on i: F_t = −k_t ξ − η_t u_t, k_t = 8 G* a,
///   η_t = 2√(5/6) β √(k_t m*), where u_t is the tangential velocity of i's
///   contact point relative to j's and ξ \[m\] accumulates u_t dt; the spring
///   is rotated into the current tangent plane each step with its magnitude
///   kept; |F_t| ≤ μ|F_n| (μ times the magnitude of the total normal force),
///   and on slip the spring is reset to the Coulomb limit,
///   ξ = −(F_t + η_t u_t)/k_t (LAMMPS style). By default
///   ([`TangentialModel::EnergyConserving`]) ξ is also rescaled by
///   √(k_t,old/k_t,new) when the overlap changes, so that loading or
///   unloading a strained contact does no spurious work; the history then
///   holds √k_t ξ. [`TangentialModel::Displacement`] is the literal DESIGN §4 /
///   LAMMPS `tangential mindlin` variant (history ξ);
/// * lever arms a_i = dist·r_i/(r_i + r_j), a_j = dist − a_i (contact point
///   on the line of centres, a_i + a_j = dist), contact velocity
///   u = v_i − v_j + (a_i ω_i + a_j ω_j) × n, torques τ_i = a_i n × F_t,
///   τ_j = a_j n × F_t: angular momentum is conserved exactly. The paper's
///   lever arm r n differs by O(δ).
///
/// Edges: δ ≤ 0 (including δ = 0 and NaN) gives zero output and resets the
/// spring (when dt > 0); dist = 0 uses n = +z and zero lever arms (finite).
/// `dt = 0` never writes the history. [`energy`](PairForce::energy) reports
/// the normal elastic potential (8/15) E* √R* δ^{5/2} only (the
/// conservative part; the tangential spring is not a potential).
///
/// The history is the spring of i relative to j: the engine must evaluate a
/// pair with a fixed orientation (i, j) for its lifetime.
///
/// One material pair per law: species are ignored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlin {
    p: Params,
}

impl HertzMindlin {
    /// Friction coefficient between the paper's spheres \[-\].
    pub const PAPER_FRICTION: f64 = 0.2;
    /// Default (dry) coefficient of restitution \[-\] (an assumption; the paper gives none).
    pub const PAPER_RESTITUTION: f64 = 0.5;

    /// A law from effective moduli E* \[Pa\] and G* \[Pa\], coefficient of
    /// restitution e ∈ (0, 1] and friction coefficient μ ≥ 0.
    pub fn new(e_eff: f64, g_eff: f64, restitution: f64, friction: f64) -> Result<Self, ContactError> {
        Ok(Self { p: Params::new(e_eff, g_eff, restitution, friction)? })
    }

    /// A law for spheres of materials `a` and `b` (E* from
    /// [`Material::effective_modulus`], G* from
    /// [`Material::effective_shear_modulus`]).
    pub fn from_materials(a: &Material, b: &Material, restitution: f64, friction: f64) -> Result<Self, ContactError> {
        Self::new(Material::effective_modulus(a, b), Material::effective_shear_modulus(a, b), restitution, friction)
    }

    /// The paper's defaults: silica spheres (E = 73 GPa, ν = 0.17),
    /// e = 0.5, μ = 0.2.
    pub fn paper() -> Self {
        let m = Material::silica();
        Self {
            p: Params {
                e_eff: Material::effective_modulus(&m, &m),
                g_eff: Material::effective_shear_modulus(&m, &m),
                restitution: Self::PAPER_RESTITUTION,
                beta: damping_ratio(Self::PAPER_RESTITUTION),
                friction: Self::PAPER_FRICTION,
                no_attraction: true,
                tangential: TangentialModel::EnergyConserving,
            },
        }
    }
}

impl PairForce for HertzMindlin {
    /// Tangential spring of i relative to j: √k_t ξ \[√(N m)\] by default, ξ \[m\]
    /// with [`TangentialModel::Displacement`].
    type History = Vec3;

    fn cutoff(&self) -> f64 {
        0.0
    }

    #[inline]
    fn eval(&self, g: &PairGeom, xi: &mut Vec3, dt: f64) -> PairOut {
        let delta = -g.gap;
        if delta <= 0.0 || delta.is_nan() {
            if dt > 0.0 {
                *xi = Vec3::ZERO;
            }
            return PairOut::ZERO;
        }
        let ai = g.dist * (g.i.radius / (g.i.radius + g.j.radius));
        let aj = g.dist - ai;
        let n = g.n;
        let u = g.i.vel - g.j.vel + (ai * g.i.omega + aj * g.j.omega).cross(n);
        let c = Contact { r_eff: g.effective_radius(), m_eff: g.effective_mass(), delta, n, u };
        let (force, f_t) = self.p.force(&c, xi, dt);
        let t = n.cross(f_t);
        PairOut { force, torque_i: ai * t, torque_j: aj * t }
    }

    fn energy(&self, g: &PairGeom) -> Option<f64> {
        Some(formulas::hertz_energy(self.p.e_eff, g.effective_radius(), -g.gap))
    }
}

/// Hertz–Mindlin sphere–substrate contact (plane z = 0 at rest, normal +z):
/// the law of [`HertzMindlin`] with m* = m and R* = r, n = −z (from the
/// sphere to the substrate), overlap δ = r − z, and its own friction
/// coefficient and restitution (a [`WallForce`] with a per-sphere spring).
///
/// Lever arm a = r − δ/2 (the middle of the overlap, i.e. the contact plane
/// of two bodies of equal compliance; clamped at 0), contact velocity
/// u = v + a ω × n, torque τ = a n × F_t. The paper's r differs by O(δ).
/// Edges as for [`HertzMindlin`]; a centre on or below the plane is finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzMindlinWall {
    p: Params,
}

impl HertzMindlinWall {
    /// Friction coefficient between the paper's spheres and substrate \[-\].
    pub const PAPER_FRICTION: f64 = 0.02;
    /// Default (dry) coefficient of restitution \[-\] (an assumption).
    pub const PAPER_RESTITUTION: f64 = 0.5;

    /// A law from effective moduli E* \[Pa\] and G* \[Pa\] of the sphere–substrate
    /// pair, coefficient of restitution e ∈ (0, 1] and friction μ ≥ 0.
    pub fn new(e_eff: f64, g_eff: f64, restitution: f64, friction: f64) -> Result<Self, ContactError> {
        Ok(Self { p: Params::new(e_eff, g_eff, restitution, friction)? })
    }

    /// A law for a sphere of material `sphere` on a substrate of material `substrate`.
    pub fn from_materials(
        sphere: &Material,
        substrate: &Material,
        restitution: f64,
        friction: f64,
    ) -> Result<Self, ContactError> {
        Self::new(
            Material::effective_modulus(sphere, substrate),
            Material::effective_shear_modulus(sphere, substrate),
            restitution,
            friction,
        )
    }

    /// The paper's defaults: silica spheres on glass (= silica), e = 0.5, μ = 0.02.
    pub fn paper() -> Self {
        Self { p: HertzMindlin::paper().p }.with_friction_unchecked(Self::PAPER_FRICTION)
    }

    fn with_friction_unchecked(mut self, mu: f64) -> Self {
        self.p.friction = mu;
        self
    }
}

/// The parameter builders and getters both contact laws share (they both
/// wrap a [`Params`] in a field `p`), written once.
macro_rules! params_api {
    ($law:ident) => {
        impl $law {
            /// Switches the no-attraction clamp of the total normal force (default on).
            pub fn with_no_attraction(mut self, on: bool) -> Self {
                self.p.no_attraction = on;
                self
            }
            /// Chooses the tangential spring variant (default [`TangentialModel::EnergyConserving`]).
            pub fn with_tangential_model(mut self, model: TangentialModel) -> Self {
                self.p.tangential = model;
                self
            }
            /// The tangential spring variant.
            pub fn tangential_model(&self) -> TangentialModel {
                self.p.tangential
            }
            /// Whether the total normal force is clamped at zero.
            pub fn no_attraction(&self) -> bool {
                self.p.no_attraction
            }
            /// Effective Young's modulus E* \[Pa\].
            pub fn effective_modulus(&self) -> f64 {
                self.p.e_eff
            }
            /// Effective shear modulus G* \[Pa\].
            pub fn effective_shear_modulus(&self) -> f64 {
                self.p.g_eff
            }
            /// Coefficient of restitution e \[-\].
            pub fn restitution(&self) -> f64 {
                self.p.restitution
            }
            /// Damping ratio β = −ln e/√(ln²e + π²) \[-\].
            pub fn damping_ratio(&self) -> f64 {
                self.p.beta
            }
            /// Friction coefficient μ \[-\].
            pub fn friction(&self) -> f64 {
                self.p.friction
            }
            /// Elastic contact time \[s\] at impact speed `v` \[m/s\] for effective
            /// mass `m_eff` \[kg\] and radius `r_eff` \[m\] (on the substrate: the
            /// sphere's own; see [`formulas::hertz_contact_time`]).
            pub fn contact_time(&self, m_eff: f64, r_eff: f64, v: f64) -> f64 {
                formulas::hertz_contact_time(m_eff, r_eff, self.p.e_eff, v)
            }
            /// Elastic peak overlap \[m\] of that impact (see [`formulas::hertz_peak_overlap`]).
            pub fn peak_overlap(&self, m_eff: f64, r_eff: f64, v: f64) -> f64 {
                formulas::hertz_peak_overlap(m_eff, r_eff, self.p.e_eff, v)
            }
            /// Normal stiffness S_n = 2 E* √(R* δ) \[N/m\] at overlap δ \[m\].
            pub fn normal_stiffness(&self, r_eff: f64, overlap: f64) -> f64 {
                formulas::hertz_normal_stiffness(self.p.e_eff, r_eff, overlap)
            }
            /// Tangential stiffness k_t = 8 G* √(R* δ) \[N/m\] at overlap δ \[m\].
            pub fn tangential_stiffness(&self, r_eff: f64, overlap: f64) -> f64 {
                formulas::mindlin_tangential_stiffness(self.p.g_eff, r_eff, overlap)
            }
        }

        impl Default for $law {
            /// The paper's defaults (`paper()`).
            fn default() -> Self {
                Self::paper()
            }
        }
    };
}

params_api!(HertzMindlin);
params_api!(HertzMindlinWall);

impl WallForce for HertzMindlinWall {
    /// Tangential spring of the sphere relative to the substrate (as for
    /// [`HertzMindlin`]: √k_t ξ \[√(N m)\] by default, ξ \[m\] with
    /// [`TangentialModel::Displacement`]).
    type History = Vec3;

    fn cutoff(&self) -> f64 {
        0.0
    }

    #[inline]
    fn eval(&self, g: &WallGeom, xi: &mut Vec3, dt: f64) -> BodyOut {
        let delta = -g.gap;
        if delta <= 0.0 || delta.is_nan() {
            if dt > 0.0 {
                *xi = Vec3::ZERO;
            }
            return BodyOut::ZERO;
        }
        let b = &g.body;
        let n = Vec3::NEG_Z;
        let arm = (b.radius - 0.5 * delta).max(0.0);
        let u = b.vel + arm * b.omega.cross(n);
        let (force, f_t) = self.p.force(&Contact { r_eff: b.radius, m_eff: b.mass, delta, n, u }, xi, dt);
        BodyOut { force, torque: arm * n.cross(f_t) }
    }

    fn energy(&self, g: &WallGeom) -> Option<f64> {
        Some(formulas::hertz_energy(self.p.e_eff, g.body.radius, -g.gap))
    }
}
