//! CSV export of the points: one row per point of every branch, for the chosen DOFs.

use qzs_model::response::document::Document;
use std::fmt::Write;

/// Columns `branch,point,omega,stability,T_<dof>_dB…,<coef>_<dof>…` (for `trace --vary KEY`,
/// `KEY` after `omega`: the continued parameter); floats in shortest round-trip form.
pub fn render(doc: &Document, dofs: &[usize]) -> String {
    let continuation = &doc.provenance.continuation;
    let varied = continuation.omega.is_some();
    let mut o = String::from("branch,point,omega");
    if varied {
        let _ = write!(o, ",{}", continuation.parameter);
    }
    o.push_str(",stability");
    for &d in dofs {
        let _ = write!(o, ",T_{}_dB", doc.dofs[d]);
    }
    for c in &doc.coefficients {
        for &d in dofs {
            let _ = write!(o, ",{c}_{}", doc.dofs[d]);
        }
    }
    o.push('\n');
    for b in &doc.branches {
        for (i, p) in b.points.iter().enumerate() {
            let _ = write!(o, "{},{i},{}", b.id, p.omega);
            if varied {
                let _ = write!(o, ",{}", p.lambda());
            }
            let _ = write!(o, ",{}", p.stability.name());
            for &d in dofs {
                let _ = write!(o, ",{}", p.t_db[d]);
            }
            for block in &p.state {
                for &d in dofs {
                    let _ = write!(o, ",{}", block[d]);
                }
            }
            o.push('\n');
        }
    }
    o
}
