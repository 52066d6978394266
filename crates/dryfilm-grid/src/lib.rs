//! # dryfilm-grid
//!
//! Neighbour search for dryfilm: a cell list ([`CellGrid`]) periodic in x and
//! y (and in z when [`Domain::lz`](dryfilm_core::Domain::lz) is `Some`),
//! open above the substrate otherwise; a Verlet list with skin
//! ([`PairList`]) that stores one history per pair keyed by the pair's
//! stable particle ids; and the fused, thread-count-independent pair-force
//! loop ([`PairList::accumulate`]).
//!
//! * [`CellGrid::query`] gives a [`dryfilm_core::NeighbourQuery`] for
//!   many-body forces (radius search and horizontal ring search).
//! * [`spatial_order`] sorts storage by cell for cache locality.
//!
//! Units: SI (`m`) throughout. Boxes as small as one or two cells across
//! are handled (a cell is never visited twice by one search), and an open z
//! axis never needs memory proportional to the height range (layers are
//! hashed when the particles' z-extent is large).
//!
//! ```
//! use dryfilm_core::{Domain, Material, PairForce, PairGeom, PairOut, Particles, Vec3};
//! use dryfilm_grid::PairList;
//!
//! struct Spring;
//! impl PairForce for Spring {
//!     type History = ();
//!     fn cutoff(&self) -> f64 { 0.0 }
//!     fn eval(&self, g: &PairGeom, _: &mut (), _: f64) -> PairOut {
//!         PairOut::central(1e3 * g.gap.min(0.0) * g.n)
//!     }
//! }
//!
//! let domain = Domain::film(1e-6, 1e-6)?;
//! let mut p = Particles::new();
//! let m = Material::silica();
//! p.push_sphere(Vec3::new(0.1e-6, 0.5e-6, 30e-9), 25e-9, &m, 0)?;
//! p.push_sphere(Vec3::new(0.145e-6, 0.5e-6, 30e-9), 25e-9, &m, 0)?; // 5 nm overlap
//! let mut list = PairList::<()>::new(5e-9)?;
//! list.update(&p, &domain, Spring.cutoff())?;
//! let (mut f, mut t) = (vec![Vec3::ZERO; 2], vec![Vec3::ZERO; 2]);
//! let stats = list.accumulate(&Spring, &p, &domain, 1e-11, &mut f, &mut t, false)?;
//! assert_eq!(stats.contacts, 1);
//! assert!(f[0].x < 0.0 && f[1].x == -f[0].x);
//! # Ok::<(), dryfilm_core::Error>(())
//! ```
#![warn(missing_docs)]
#![forbid(unsafe_code)]

mod cells;
mod minimg;
mod radial;
/// Run-time choice of the SIMD backend (re-exported from [`dryfilm_core::simd`]).
pub use dryfilm_core::simd;
pub mod slots;
mod verlet;

pub use cells::{spatial_order, CellGrid, GridQuery};
pub use radial::{radial_pair_force, RadialList};
pub use slots::{SlotStore, SlotsMut, SLOT_BLOCK};
pub use verlet::{PairList, PairStats, SortedHistories};
