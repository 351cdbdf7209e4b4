//! Resolution of an `ALGEBRA` argument: a built-in name or a spec file.

use std::path::Path;

use lie_core::{Error, LieAlgebra, Spec, catalogue};

/// The algebra named by `arg`: a catalogue name (`rigid-body`,
/// `chained:5`, ...) or the path of a TOML spec file with a `basis`.
pub fn algebra(arg: &str) -> Result<LieAlgebra, Error> {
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
