//! The space a case is built in, by its dimension: where the command line turns a case into a
//! simulation of the plane ([`Vec2`]) or of space ([`Vec3`]), for `bench` and `validate`.

use airwater_case::{Built, Case, CaseError};
use airwater_core::Vector;
use airwater_core::math::{Vec2, Vec3};

/// A space a case can be built in.
pub(crate) trait Space: Vector {
    /// `case` built in this space.
    fn build(case: &Case) -> Result<Built<Self>, CaseError>;
}

impl Space for Vec2 {
    fn build(case: &Case) -> Result<Built<Self>, CaseError> {
        case.build()
    }
}

impl Space for Vec3 {
    fn build(case: &Case) -> Result<Built<Self>, CaseError> {
        case.build_3d()
    }
}
