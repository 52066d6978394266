//! The contact laws: [`HertzMindlin`] (sphere–sphere) and
//! [`HertzMindlinWall`] (sphere–substrate), sharing one kernel.

use crate::error::ContactError;
use crate::formulas::{self, damping_ratio, DAMPING_PREFACTOR};
use dryfilm_core::{Body, BodyOut, Material, PairForce, PairGeom, PairOut, Stiffness, Vec3, WallForce, WallGeom};

/// Number of 1-D springs of the [`TangentialModel::Mdr`] tangential model.
pub const MDR_SPRINGS: usize = 8;

/// The tangential law of a contact.
///
/// * [`Mdr`](Self::Mdr) (default): the Mindlin–Deresiewicz partial-slip
///   theory of elastic spheres with local Coulomb friction (the theory of
///   Maw, Barber & Fawcett's oblique impacts), evaluated by the method of
///   dimensionality reduction (Popov & Heß): the contact is a row of
///   [`MDR_SPRINGS`] independent tangential springs across the contact
///   diameter, each with its own displacement and its own Coulomb limit.
///   A spring that comes into contact starts unstrained, one that leaves
///   contact takes its strain with it, each slips on its own. At constant
///   overlap and without slip the contact is the Mindlin spring
///   k_t = 8 G* a. History: the spring displacements \[m\] on an adaptive
///   grid.
/// * [`EnergyConserving`](Self::EnergyConserving): one spring whose stored
///   energy ½ k_t |ξ|² is unchanged by normal motion (history √k_t ξ
///   \[√(N m)\], F_t = −√k_t h − η_t u_t). No energy is created, but under
///   changing overlap the tangential response is not Mindlin–Deresiewicz's:
///   an elastic impact at a small angle leaves with 99 % of its tangential
///   contact-point velocity where the theory gives 32 % (docs/physics.md).
/// * [`Displacement`](Self::Displacement): one spring ξ \[m\] with
///   F_t = −k_t ξ − η_t u_t (DESIGN §4 literally, LAMMPS `tangential
///   mindlin`). Because k_t rises while the contact is loaded at fixed ξ and
///   falls while it is unloaded, the spring does work ∫ ½ (dk_t/dt) |ξ|² dt
///   that can be positive: an elastic oblique impact can leave with more
///   kinetic energy than it came with (up to ~0.5 %, and 104 % of the
///   incoming tangential contact-point velocity at small angles).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TangentialModel {
    /// Mindlin–Deresiewicz partial slip by the method of dimensionality reduction.
    #[default]
    Mdr,
    /// One spring; stored spring energy kept when δ changes (history √k_t ξ).
    EnergyConserving,
    /// One spring; displacement kept when δ changes (history ξ), LAMMPS `mindlin`.
    Displacement,
}

/// Tangential state of one contact (the contact laws' `History`).
///
/// With [`TangentialModel::Mdr`], `springs[k]` is the displacement \[m\] of
/// the 1-D spring at distance (k + ½)·`width` from the contact centre (the
/// springs of the method of dimensionality reduction, mirrored on the
/// other side), `width` \[m\] the spacing (0 before the first evaluation in
/// contact). The grid adapts to the contact radius a: it is halved
/// (every spring split in two) while a < `MDR_SPRINGS`·width/4 and doubled
/// (neighbours merged, force conserved) while a > `MDR_SPRINGS`·width, so
/// that 2–8 springs are in contact. With the single-spring models only
/// `springs[0]` is used (ξ \[m\] or √k_t ξ \[√(N m)\]) and `width` is 0.
///
/// Vectors are in the global frame and are rotated into the current
/// tangent plane at every step with their magnitude kept.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct TangentialHistory {
    /// Spring displacements (see the type's documentation).
    pub springs: [Vec3; MDR_SPRINGS],
    /// Spring spacing \[m\] of the [`TangentialModel::Mdr`] grid (0: none yet).
    pub width: f64,
}

impl TangentialHistory {
    /// No contact: every spring unstrained, no grid.
    pub const EMPTY: Self = Self { springs: [Vec3::ZERO; MDR_SPRINGS], width: 0.0 };

    /// Whether the state is that of no contact: no MDR grid (`width` 0) and
    /// an unstrained first spring. That is all any law reads of a state
    /// without a grid (the single-spring models use `springs[0]` only, and
    /// the MDR law clears every spring when it starts a grid), so the other
    /// springs need not be compared: this is checked for every pair and
    /// every sphere out of contact at every step.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.width == 0.0 && self.springs[0] == Vec3::ZERO
    }
}

/// Rotates `s` into the plane normal to `n` with its magnitude kept.
#[inline]
fn project(s: Vec3, n: Vec3) -> Vec3 {
    let s2 = s.length_squared();
    if s2 > 0.0 {
        let p = s - s.dot(n) * n;
        let p2 = p.length_squared();
        if p2 > 0.0 {
            return p * (s2 / p2).sqrt();
        }
        return Vec3::ZERO;
    }
    s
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
    /// β \[-\]: [`formulas::damping_ratio_clamped`]`(e)` with the clamp,
    /// [`damping_ratio`]`(e)` without.
    beta: f64,
    /// μ \[-\] of a contact between wet bodies.
    friction: f64,
    /// μ \[-\] of a contact with a dry member ([`Body::dry`]); equal to
    /// `friction` unless set apart.
    friction_dry: f64,
    /// Clamp the total normal force at zero.
    no_attraction: bool,
    /// Tangential spring variant.
    tangential: TangentialModel,
}

impl Params {
    /// The normal stiffness and Voigt damping of a contact of effective
    /// radius `r_eff` \[m\] and mass `m_eff` \[kg\] under the compressive
    /// load `load` \[N\] (Hertz overlap δ = (3F/(4E*√R*))^{2/3}): the
    /// tangent k = 2E*√(R*δ) and η_n = 2√(5/6) β √(k m*) of [`Self::force`],
    /// with this law's β (so the clamp's choice of β is the advisor's too).
    /// `None` for a load, radius or mass that is not positive and finite.
    fn stiffness(&self, r_eff: f64, m_eff: f64, load: f64) -> Option<Stiffness> {
        let ok = |x: f64| x > 0.0 && x.is_finite();
        if !(ok(r_eff) && ok(m_eff) && ok(load)) {
            return None;
        }
        let delta = (3.0 * load / (4.0 * self.e_eff * r_eff.sqrt())).powf(2.0 / 3.0);
        let k = 2.0 * self.e_eff * (r_eff * delta).sqrt();
        Some(Stiffness::new(k, DAMPING_PREFACTOR * self.beta * (k * m_eff).sqrt()))
    }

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
        Ok(Self::unchecked(e_eff, g_eff, restitution, check_friction(friction)?))
    }

    /// Builds without validation (the inputs are known to be valid).
    fn unchecked(e_eff: f64, g_eff: f64, restitution: f64, friction: f64) -> Self {
        Self {
            e_eff,
            g_eff,
            restitution,
            beta: formulas::damping_ratio_clamped(restitution),
            friction,
            friction_dry: friction,
            no_attraction: true,
            tangential: TangentialModel::Mdr,
        }
    }

    /// Switches the clamp and the damping ratio that goes with it.
    fn set_no_attraction(&mut self, on: bool) {
        self.no_attraction = on;
        self.beta =
            if on { formulas::damping_ratio_clamped(self.restitution) } else { damping_ratio(self.restitution) };
    }

    /// The friction coefficient μ \[-\] of a contact whose members are
    /// dry (`dry`: either member is) or both wet.
    #[inline]
    fn friction_of(&self, dry: bool) -> f64 {
        if dry {
            self.friction_dry
        } else {
            self.friction
        }
    }

    /// Force on body i of the contact `c` with friction coefficient `mu`
    /// \[-\]. Advances the tangential state `hist` by `dt` \[s\] (untouched
    /// at dt = 0). Returns the total force on i \[N\] and its tangential
    /// part \[N\].
    #[inline]
    fn force(&self, c: &Contact, mu: f64, hist: &mut TangentialHistory, dt: f64) -> (Vec3, Vec3) {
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
        let cap = mu * f_n.abs();
        let u_t = u - u_n * n;

        // dt = 0 must not write the history: work on a copy then
        let mut copy;
        let h = if dt > 0.0 {
            hist
        } else {
            copy = *hist;
            &mut copy
        };
        let f_t = if !(k_t > 0.0 && a.is_finite()) {
            // R* δ underflowed (or garbage): no tangential stiffness
            *h = TangentialHistory::EMPTY;
            Vec3::ZERO
        } else if self.tangential == TangentialModel::Mdr {
            self.mdr(h, a, delta, r_eff, n, u_t, eta_t, cap, dt)
        } else {
            // one spring, rotated into the current tangent plane, |h| kept;
            // h = w ξ with w = 1 (displacement) or √k_t (energy conserving)
            let w = if self.tangential == TangentialModel::Displacement { 1.0 } else { k_t.sqrt() };
            let mut s = project(h.springs[0], n) + (w * dt) * u_t;
            let mut f_t = -(k_t / w) * s - eta_t * u_t;
            // Coulomb: |F_t| ≤ μ |F_n|; on slip truncate the spring (LAMMPS style)
            let ft2 = f_t.length_squared();
            if ft2 > cap * cap {
                f_t *= cap / ft2.sqrt();
                s = -(f_t + eta_t * u_t) * (w / k_t);
            }
            h.springs[0] = s;
            f_t
        };
        (-f_n * n + f_t, f_t)
    }

    /// The [`TangentialModel::Mdr`] tangential force \[N\] on i: 1-D springs
    /// of shear stiffness 2G_M per unit length (G_M = 4G*, so that a uniform
    /// displacement ξ of the 2a-wide row gives −8G*a ξ), spring k at
    /// x_k = (k + ½)w in contact while x_k < a, normal displacement
    /// u_z = δ − x_k²/R* (the MDR profile of a sphere), Coulomb limit of
    /// each spring ∝ u_z and normalised so that the limits add up to μ|F_n|.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn mdr(
        &self,
        h: &mut TangentialHistory,
        a: f64,
        delta: f64,
        r_eff: f64,
        n: Vec3,
        u_t: Vec3,
        eta_t: f64,
        cap: f64,
        dt: f64,
    ) -> Vec3 {
        const N: usize = MDR_SPRINGS;
        let s = &mut h.springs;
        let mut w = h.width;
        if !(w > 0.0 && w.is_finite()) {
            *s = [Vec3::ZERO; N];
            w = 2.0 * a / N as f64;
        }
        // adapt the grid: 2–8 springs in contact
        while a > N as f64 * w {
            for k in 0..N / 2 {
                s[k] = 0.5 * (s[2 * k] + s[2 * k + 1]);
            }
            s[N / 2..].fill(Vec3::ZERO);
            w *= 2.0;
        }
        while a < 0.25 * N as f64 * w {
            for k in (0..N / 2).rev() {
                s[2 * k + 1] = s[k];
                s[2 * k] = s[k];
            }
            w *= 0.5;
        }
        // springs in contact: (k + ½) w < a, i.e. k < a/w − ½
        let mut n_in = ((a / w - 0.5).ceil().max(0.0) as usize).min(N);
        if n_in == 0 {
            // cannot happen after the refinement above; kept for robustness
            *s = [Vec3::ZERO; N];
            w = 2.0 * a / N as f64;
            n_in = N / 2;
        }
        // Σ_k (δ − x_k²/R*) over the springs in contact, x_k = (k + ½)w:
        // n δ − (w²/R*) n(4n² − 1)/12 (all terms > 0 since x_k < a)
        let nf = n_in as f64;
        let uz_sum = nf * delta - w * w / r_eff * nf * (4.0 * nf * nf - 1.0) / 12.0;
        // 1-D stiffness per spring 2 G_M w = 8 G* w
        let k_spring = 8.0 * self.g_eff * w;
        let lim_per_uz = if uz_sum > 0.0 { cap / (k_spring * uz_sum) } else { 0.0 };
        // rotate, advance and clamp the springs in contact, clear the rest
        let sum = crate::springs::Row { springs: s, n_in, n, du: dt * u_t, w, delta, r_eff, lim_per_uz }.step();
        h.width = w;
        let mut f_t = -k_spring * sum - eta_t * u_t;
        // the springs are within their limits; the dashpot may exceed μ|F_n|
        let ft2 = f_t.length_squared();
        if ft2 > cap * cap {
            f_t *= cap / ft2.sqrt();
        }
        f_t
    }
}

/// Hertz–Mindlin sphere–sphere contact with Voigt damping and Coulomb
/// friction (a [`PairForce`] with a tangential-spring history).
///
/// With overlap δ = −gap > 0, R* = r_i r_j/(r_i + r_j), m* = m_i m_j/(m_i + m_j),
/// contact radius a = √(R* δ) and n the unit vector from i to j:
///
/// * normal force on i: F_n = −[(4/3) E* √R* δ^{3/2} + η_n u_n] n, with
///   η_n = 2√(5/6) β √(S_n m*), S_n = 2 E* a, and u_n = u·n > 0 while
///   approaching; clamped at zero (never attractive) unless
///   [`with_no_attraction(false)`](Self::with_no_attraction). β is chosen so
///   that the measured coefficient of restitution is e: with the clamp
///   β = [`formulas::damping_ratio_clamped`]`(e)` (0.2553 for e = 0.5),
///   without it β = −ln e/√(ln²e + π²) (0.2155);
/// * tangential force on i ([`TangentialModel::Mdr`], default): the
///   Mindlin–Deresiewicz partial-slip contact by the method of
///   dimensionality reduction, [`MDR_SPRINGS`] springs across the contact,
///   each unstrained when it comes into contact, advanced by u_t dt, rotated
///   into the current tangent plane with its magnitude kept, and limited by
///   its own share of μ|F_n| (∝ its normal displacement δ − x²/R*); at
///   constant overlap without slip F_t = −k_t ξ with k_t = 8 G* a. Plus the
///   dashpot −η_t u_t, η_t = 2√(5/6) β √(k_t m*), u_t the tangential
///   velocity of i's contact point relative to j's; the total is capped at
///   μ|F_n|. The single-spring variants
///   ([`TangentialModel::EnergyConserving`], [`TangentialModel::Displacement`])
///   are kept for comparison (docs/physics.md: they miss the theory of
///   oblique impacts);
/// * lever arms a_i = dist·r_i/(r_i + r_j), a_j = dist − a_i (contact point
///   on the line of centres, a_i + a_j = dist), contact velocity
///   u = v_i − v_j + (a_i ω_i + a_j ω_j) × n, torques τ_i = a_i n × F_t,
///   τ_j = a_j n × F_t: angular momentum is conserved exactly. The paper's
///   lever arm r n differs by O(δ).
///
/// Edges: δ ≤ 0 (including δ = 0 and NaN) gives zero output and resets the
/// tangential state (when dt > 0); dist = 0 uses n = +z and zero lever arms (finite).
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
    #[must_use]
    pub fn paper() -> Self {
        let m = Material::silica();
        Self {
            p: Params::unchecked(
                Material::effective_modulus(&m, &m),
                Material::effective_shear_modulus(&m, &m),
                Self::PAPER_RESTITUTION,
                Self::PAPER_FRICTION,
            ),
        }
    }
}

impl PairForce for HertzMindlin {
    /// Tangential state of i relative to j ([`TangentialHistory`]).
    type History = TangentialHistory;

    fn cutoff(&self) -> f64 {
        0.0
    }

    #[inline]
    fn eval(&self, g: &PairGeom, xi: &mut TangentialHistory, dt: f64) -> PairOut {
        let delta = -g.gap;
        if delta <= 0.0 || delta.is_nan() {
            if dt > 0.0 && !xi.is_empty() {
                *xi = TangentialHistory::EMPTY;
            }
            return PairOut::ZERO;
        }
        let ai = g.dist * (g.i.radius / (g.i.radius + g.j.radius));
        let aj = g.dist - ai;
        let n = g.n;
        let u = g.i.vel - g.j.vel + (ai * g.i.omega + aj * g.j.omega).cross(n);
        let c = Contact { r_eff: g.effective_radius(), m_eff: g.effective_mass(), delta, n, u };
        let (force, f_t) = self.p.force(&c, self.p.friction_of(g.i.dry || g.j.dry), xi, dt);
        let t = n.cross(f_t);
        PairOut { force, torque_i: ai * t, torque_j: aj * t }
    }

    fn energy(&self, g: &PairGeom) -> Option<f64> {
        Some(formulas::hertz_energy(self.p.e_eff, g.effective_radius(), -g.gap))
    }

    /// The Hertz tangent stiffness at the overlap of `load` \[N\] and the
    /// law's normal Voigt damping there (R* = r_i r_j/(r_i + r_j),
    /// m* = m_i m_j/(m_i + m_j)).
    fn stiffness(&self, i: &Body, j: &Body, load: f64) -> Option<Stiffness> {
        let (r, m) = (i.radius * j.radius / (i.radius + j.radius), i.mass * j.mass / (i.mass + j.mass));
        self.p.stiffness(r, m, load)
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
    #[must_use]
    pub fn paper() -> Self {
        Self { p: HertzMindlin::paper().p }.with_friction_unchecked(Self::PAPER_FRICTION)
    }

    fn with_friction_unchecked(mut self, mu: f64) -> Self {
        self.p.friction = mu;
        self.p.friction_dry = mu;
        self
    }
}

/// `mu` if it is a valid friction coefficient (≥ 0 and finite), else
/// [`ContactError::Friction`].
fn check_friction(mu: f64) -> Result<f64, ContactError> {
    if mu >= 0.0 && mu.is_finite() {
        Ok(mu)
    } else {
        Err(ContactError::Friction { value: mu })
    }
}

/// The parameter builders and getters both contact laws share (they both
/// wrap a [`Params`] in a field `p`), written once.
macro_rules! params_api {
    ($law:ident) => {
        impl $law {
            /// Switches the no-attraction clamp of the total normal force
            /// (default on). The damping ratio follows, so that the measured
            /// coefficient of restitution stays e: with the clamp
            /// β = [`formulas::damping_ratio_clamped`]`(e)`, without it
            /// β = [`damping_ratio`]`(e)`.
            pub fn with_no_attraction(mut self, on: bool) -> Self {
                self.p.set_no_attraction(on);
                self
            }
            /// Chooses the tangential law (default [`TangentialModel::Mdr`]).
            pub fn with_tangential_model(mut self, model: TangentialModel) -> Self {
                self.p.tangential = model;
                self
            }
            /// The tangential law.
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
            /// Damping ratio β \[-\] of both dashpots: the β whose clamped
            /// Hertz–Voigt impact has restitution e
            /// ([`formulas::damping_ratio_clamped`]), or −ln e/√(ln²e + π²)
            /// without the clamp.
            pub fn damping_ratio(&self) -> f64 {
                self.p.beta
            }
            /// Friction coefficient μ \[-\] of a contact between wet bodies
            /// (and of every contact unless [`with_dry_friction`](Self::with_dry_friction) set another).
            pub fn friction(&self) -> f64 {
                self.p.friction
            }
            /// Friction coefficient μ \[-\] of a contact with a dry member
            /// ([`Body::dry`]); [`friction`](Self::friction) unless set apart.
            pub fn dry_friction(&self) -> f64 {
                self.p.friction_dry
            }
            /// Sets the friction coefficient μ ≥ 0 \[-\] of a contact with a
            /// dry member ([`Body::dry`]: a sphere out of the liquid). The
            /// Coulomb limit is then μ_dry |F_n| for such a contact and
            /// [`friction`](Self::friction) |F_n| between wet bodies.
            ///
            /// # Errors
            /// [`ContactError::Friction`] for μ < 0 or not finite.
            pub fn with_dry_friction(mut self, mu: f64) -> Result<Self, ContactError> {
                self.p.friction_dry = check_friction(mu)?;
                Ok(self)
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
    /// Tangential state of the sphere relative to the substrate ([`TangentialHistory`]).
    type History = TangentialHistory;

    fn cutoff(&self) -> f64 {
        0.0
    }

    #[inline]
    fn eval(&self, g: &WallGeom, xi: &mut TangentialHistory, dt: f64) -> BodyOut {
        let delta = -g.gap;
        if delta <= 0.0 || delta.is_nan() {
            if dt > 0.0 && !xi.is_empty() {
                *xi = TangentialHistory::EMPTY;
            }
            return BodyOut::ZERO;
        }
        let b = &g.body;
        let n = Vec3::NEG_Z;
        let arm = (b.radius - 0.5 * delta).max(0.0);
        let u = b.vel + arm * b.omega.cross(n);
        let c = Contact { r_eff: b.radius, m_eff: b.mass, delta, n, u };
        let (force, f_t) = self.p.force(&c, self.p.friction_of(b.dry), xi, dt);
        BodyOut { force, torque: arm * n.cross(f_t) }
    }

    fn energy(&self, g: &WallGeom) -> Option<f64> {
        Some(formulas::hertz_energy(self.p.e_eff, g.body.radius, -g.gap))
    }

    /// The Hertz tangent stiffness at the overlap of `load` \[N\] and the
    /// law's normal Voigt damping there (R* = r, m* = m).
    fn stiffness(&self, b: &Body, load: f64) -> Option<Stiffness> {
        self.p.stiffness(b.radius, b.mass, load)
    }
}
