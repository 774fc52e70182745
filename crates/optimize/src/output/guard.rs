//! Guards on the paths a run writes, checked before anything is written:
//! no output may be one of the run's inputs, an output named on the command
//! line is not a directory, and its directory exists.

use super::same_file;
use std::path::Path;

/// Refuses any output that is one of the run's inputs (the same canonical
/// path, or the same device and inode: symbolic and hard links and other
/// spellings count), before anything is written.
pub fn refuse_inputs<E: Into<anyhow::Error>>(
    outputs: &[(&str, std::path::PathBuf, String)],
    inputs: &[(std::path::PathBuf, String)],
    error: impl Fn(&str, String, String) -> E,
) -> anyhow::Result<()> {
    for (field, path, what) in outputs {
        if let Some((input, is)) = inputs.iter().find(|(i, _)| same_file(path, i)) {
            return Err(error(
                field,
                format!(
                    "{what} is {is}, {:?}, and would replace it (give another path)",
                    input.display().to_string()
                ),
                format!("{:?}", path.display().to_string()),
            )
            .into());
        }
    }
    Ok(())
}

/// An output path that is a directory is an error.
pub fn not_a_directory<E: Into<anyhow::Error>>(
    path: &Path,
    error: impl Fn(String, String) -> E,
) -> anyhow::Result<()> {
    if path.is_dir() {
        return Err(error(
            "is a directory".into(),
            format!("{:?}", path.display().to_string()),
        )
        .into());
    }
    Ok(())
}

/// A directory named on the command line must exist (a typo must not
/// create one); only the default `results/` is created as needed.
pub fn missing_dir<E: Into<anyhow::Error>>(
    path: &Path,
    what: &str,
    error: impl Fn(String, String) -> E,
) -> anyhow::Result<()> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => Err(error(
            format!(
                "{what} {:?} does not exist (create it first)",
                dir.display().to_string()
            ),
            format!("{:?}", path.display().to_string()),
        )
        .into()),
        _ => Ok(()),
    }
}
