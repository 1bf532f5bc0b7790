//! Matrices of a model file given as files (`mass = { file = "beam_M.npy" }`), relative to the
//! model file's folder: NumPy's `.npy` (a 2-D float64 array, either order; `npyz`) or Matrix
//! Market `.mtx` (coordinate or array, general or symmetric; nalgebra-sparse's reader). Their
//! rows then go through the same checks as inline ones.

use super::spec::MatrixSpec;
use super::ModelFileError;
use nalgebra::DMatrix;
use std::borrow::Cow;
use std::path::Path;

/// The rows of `matrix` (key `key`): as written, or read from its file in `dir`.
///
/// # Errors
/// `key.file`: the file cannot be read, is not a 2-D float64 `.npy` or a Matrix Market file, or
/// has another extension.
pub fn rows<'a>(
    key: &str,
    matrix: &'a MatrixSpec,
    dir: &Path,
) -> Result<Cow<'a, [Vec<f64>]>, ModelFileError> {
    let file = match matrix {
        MatrixSpec::Rows(rows) => return Ok(Cow::Borrowed(rows)),
        MatrixSpec::File { file } => file,
    };
    let error = |message: String| ModelFileError {
        key: format!("{key}.file"),
        message: format!("{file}: {message}"),
    };
    let path = dir.join(file);
    let m = match path.extension().and_then(|e| e.to_str()) {
        Some("npy") => npy(&path).map_err(error)?,
        Some("mtx") => mtx(&path).map_err(error)?,
        _ => return Err(error("unknown kind; must end in .npy or .mtx".into())),
    };
    Ok(Cow::Owned(
        m.row_iter().map(|r| r.iter().copied().collect()).collect(),
    ))
}

/// A 2-D float64 `.npy` array.
fn npy(path: &Path) -> Result<DMatrix<f64>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read ({e})"))?;
    let array = npyz::NpyFile::new(&bytes[..]).map_err(|e| format!("not a .npy file ({e})"))?;
    let (shape, order) = (array.shape().to_vec(), array.order());
    let [rows, cols] = shape[..] else {
        return Err(format!(
            "a {}-dimensional array; must be 2-dimensional",
            shape.len()
        ));
    };
    let values: Vec<f64> = array
        .into_vec()
        .map_err(|e| format!("not a float64 array ({e})"))?;
    let (rows, cols) = (rows as usize, cols as usize);
    Ok(match order {
        npyz::Order::C => DMatrix::from_row_slice(rows, cols, &values),
        npyz::Order::Fortran => DMatrix::from_column_slice(rows, cols, &values),
    })
}

/// A Matrix Market file, dense.
fn mtx(path: &Path) -> Result<DMatrix<f64>, String> {
    let coo =
        nalgebra_sparse::io::load_coo_from_matrix_market_file::<f64, _>(path).map_err(|e| {
            let e = e.to_string().replace('\n', " ");
            format!("not a readable Matrix Market file ({e})")
        })?;
    Ok(DMatrix::from(&coo))
}
