//! Paper–paper contact: the sheet never passes through itself.
//!
//! Layers of paper of thickness `t` keep their mid-surfaces at least `t` apart. The model is
//! incremental potential contact (Li et al. 2020) with the thickness offset of its
//! codimensional variant (Li et al. 2021):
//!
//! - [`distance`]: point–triangle and edge–edge distances, classified by closest features,
//!   with exact derivatives;
//! - [`barrier`]: a log barrier on the gap `d − t` within a range ĝ, mollified for nearly
//!   parallel edges;
//! - [`broad`]: candidate pairs from bounding-volume hierarchies over swept boxes;
//! - [`ccd`]: additive continuous collision detection, which caps every Newton step so that
//!   no pair closes its gap;
//! - [`friction`]: lagged smooth Coulomb friction between touching layers;
//! - [`penalty`]: a plain penalty spring, the baseline the barrier is compared with;
//! - [`ContactSet`]: the sheet's primitives and candidates, feeding the solver.
//!
//! Which pairs count: every vertex against every face, and every edge against every edge,
//! except pairs that share a vertex and pairs already within reach in the flat sheet
//! (triangle neighbours across a vertex fan, the two sides of a cut). At a crease folded
//! towards 180°, the two faces on its sides share an edge and are never a pair, but the
//! vertex opposite the crease in one face and the other face are: the fold closes only until
//! that vertex is `t` from the other face, i.e. to `180° − asin(t / h)` or less for a
//! vertex at distance `h` from the crease line, the room a real crease of that paper needs.

pub mod barrier;
pub mod broad;
pub mod ccd;
pub mod closed_form;
pub mod distance;
pub mod friction;
mod params;
pub mod penalty;
mod set;

pub use barrier::{Barrier, Mollifier, PairEnergy};
pub use broad::{Candidates, Pair};
pub use ccd::PairShape;
pub use distance::DistanceType;
pub use friction::FrictionPair;
pub use params::{ContactMethod, ContactParams};
pub use set::{default_stiffness, ContactEval, ContactSet, ContactTimes, Intersection};
