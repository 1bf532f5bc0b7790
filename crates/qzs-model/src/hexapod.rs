//! The hexapod in cubic configuration (Geng & Haynes), exactly as docs/model.md §4 fixes it.

use nalgebra::{Matrix6, Vector3};
use serde::{Deserialize, Serialize};

/// Number of struts and of rigid-body degrees of freedom.
pub const N: usize = 6;

/// Geometry of the cubic hexapod, nondimensional (lengths in units of R).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HexapodGeometry {
    /// Strut length L̄ (the cube's edge). Table 1: 35.
    pub edge_length: f64,
    /// Distance Z̄_c from the payload centroid down to the plane of the upper joints. Table 1: 5.
    pub plate_offset: f64,
}

/// One strut: its joints and the unit vector from the lower joint to the upper joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Strut {
    /// Upper joint b̄_i (on the payload plate), relative to the payload centroid.
    pub upper: Vector3<f64>,
    /// Lower joint (on the base), relative to the payload centroid.
    pub lower: Vector3<f64>,
    /// Unit vector s_i from the lower joint to the upper joint.
    pub direction: Vector3<f64>,
}

/// The six struts in docs/model.md §4's order and the small-displacement Jacobian J (δ̄ = J ū).
#[derive(Debug, Clone, PartialEq)]
pub struct Hexapod {
    /// Geometry this hexapod was built from.
    pub geometry: HexapodGeometry,
    /// Struts 1..6: (90→30), (90→150), (210→150), (210→270), (330→270), (330→30) in azimuth degrees.
    pub struts: [Strut; N],
    /// Row i is [s_iᵀ, (b̄_i × s_i)ᵀ]: strut elongations δ̄ = J ū for ū = (x̄, ȳ, z̄, θx, θy, θz).
    pub jacobian: Matrix6<f64>,
}

impl Hexapod {
    /// Builds the cubic configuration: upper joints at radius r̄ = L̄√(2/3), azimuths 90°, 210°, 330°,
    /// height −Z̄_c; lower joints at the same radius, azimuths 30°, 150°, 270°, a further L̄/√3 below.
    pub fn cubic(geometry: HexapodGeometry) -> Self {
        let radius = geometry.edge_length * (2.0f64 / 3.0).sqrt();
        let z_upper = -geometry.plate_offset;
        let z_lower = z_upper - geometry.edge_length / 3.0f64.sqrt();
        let joint = |azimuth_deg: f64, z: f64| {
            let a = azimuth_deg.to_radians();
            Vector3::new(radius * a.cos(), radius * a.sin(), z)
        };
        let mut struts = [Strut {
            upper: Vector3::zeros(),
            lower: Vector3::zeros(),
            direction: Vector3::zeros(),
        }; N];
        let mut jacobian = Matrix6::zeros();
        for (k, upper_azimuth) in [90.0, 210.0, 330.0].into_iter().enumerate() {
            for (j, offset) in [-60.0, 60.0].into_iter().enumerate() {
                let i = 2 * k + j;
                let upper = joint(upper_azimuth, z_upper);
                let lower = joint(upper_azimuth + offset, z_lower);
                let direction = (upper - lower).normalize();
                let moment_arm = upper.cross(&direction);
                for d in 0..3 {
                    jacobian[(i, d)] = direction[d];
                    jacobian[(i, d + 3)] = moment_arm[d];
                }
                struts[i] = Strut {
                    upper,
                    lower,
                    direction,
                };
            }
        }
        Hexapod {
            geometry,
            struts,
            jacobian,
        }
    }
}
