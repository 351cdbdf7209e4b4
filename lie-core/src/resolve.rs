//! Resolution of an algebra given by a built-in name or a spec file.
//!
//! An `ALGEBRA` argument of the command line is either a name of the
//! [`catalogue`] (`rigid-body`, `chained:5`, `free-nilpotent:2,3`, ...) or
//! the path of a TOML [`Spec`] file with a `basis`.

use std::path::Path;

use crate::{Error, LieAlgebra, Spec, catalogue};

/// The algebra named by `arg`: a catalogue name (`rigid-body`,
/// `chained:5`, ...) or the path of a TOML spec file with a `basis`.
///
/// # Errors
///
/// [`Error::UnknownAlgebra`] when `arg` is neither a built-in name nor an
/// existing file; [`Error::CatalogueParameter`] for bad parameters of a
/// parametrised name; [`Error::Io`] when the file cannot be read;
/// [`Error::Spec`] (located) when the file is not a valid spec or defines
/// no algebra.
///
/// # Examples
///
/// ```
/// use lie_core::{Error, catalogue, resolve_algebra};
///
/// assert_eq!(resolve_algebra("heisenberg").unwrap(), catalogue::heisenberg());
/// let err = resolve_algebra("no-such-algebra").unwrap_err();
/// assert!(matches!(err, Error::UnknownAlgebra { .. }));
/// ```
pub fn resolve_algebra(arg: &str) -> Result<LieAlgebra, Error> {
    if catalogue::is_builtin_name(arg) {
        return catalogue::by_name(arg);
    }
    let path = Path::new(arg);
    if !path.exists() {
        return Err(Error::UnknownAlgebra {
            name: arg.to_string(),
            known: catalogue::known_names(),
        });
    }
    let spec = Spec::from_file(path)?;
    spec.algebra.ok_or_else(|| Error::Spec {
        file: arg.to_string(),
        line: 1,
        column: 1,
        text: String::new(),
        message: "the spec has no basis = [...]: it defines no algebra".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_files_and_their_errors() {
        assert_eq!(
            resolve_algebra("chained:4").unwrap(),
            catalogue::kinematic_car()
        );
        assert!(matches!(
            resolve_algebra("chained:2"),
            Err(Error::CatalogueParameter { .. })
        ));
        assert!(matches!(
            resolve_algebra("/no/such/file.toml"),
            Err(Error::UnknownAlgebra { .. })
        ));
        let dir = std::env::temp_dir().join(format!("lie-core-resolve-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let with = dir.join("with.toml");
        std::fs::write(
            &with,
            "basis = [\"x\", \"y\", \"z\"]\n[brackets]\n\"[x,y]\" = \"z\"\n",
        )
        .unwrap();
        let g = resolve_algebra(with.to_str().unwrap()).unwrap();
        assert_eq!(g.dim(), 3);
        assert_eq!(g.step(), Some(2));
        let without = dir.join("without.toml");
        std::fs::write(&without, "name = \"nothing\"\n").unwrap();
        let err = resolve_algebra(without.to_str().unwrap()).unwrap_err();
        assert!(
            matches!(
                err,
                Error::Spec {
                    line: 1,
                    column: 1,
                    ..
                }
            ),
            "{err}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
