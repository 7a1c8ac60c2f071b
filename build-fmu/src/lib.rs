//! Packaging of the project's FMUs: which models, their archives, documentation and
//! the SSP system description. The binary (`main.rs`) builds and writes them.
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod docs;
pub mod ssp;

use std::io::Write;
use std::path::Path;

use model_description::ModelDescription;

/// One FMU of the project.
pub struct Fmu {
    /// The Cargo package that builds the shared library.
    pub crate_name: &'static str,
    /// The generated description.
    pub description: ModelDescription,
    /// HTML fragment with the model's equations and coupling notes.
    pub documentation: &'static str,
}

impl Fmu {
    /// BpvPlant.
    pub fn plant() -> Self {
        Self {
            crate_name: "fmu-plant",
            description: fmu_export::model_description::<fmu_plant::Plant>(),
            documentation: include_str!("../../fmu-plant/doc/model.html"),
        }
    }

    /// BpvController.
    pub fn controller() -> Self {
        Self {
            crate_name: "fmu-controller",
            description: fmu_export::model_description::<fmu_controller::Controller>(),
            documentation: include_str!("../../fmu-controller/doc/model.html"),
        }
    }

    /// BpvThermal.
    pub fn thermal() -> Self {
        Self {
            crate_name: "fmu-thermal",
            description: fmu_export::model_description::<fmu_thermal::Thermal>(),
            documentation: include_str!("../../fmu-thermal/doc/model.html"),
        }
    }

    /// `modelIdentifier`.
    pub fn model_identifier(&self) -> &str {
        &self.description.co_simulation.model_identifier
    }
}

/// Write a zip archive with `/` separators, deflate, and fixed timestamps so that the
/// same inputs give the same bytes.
pub fn write_zip(path: &Path, files: &[(String, Vec<u8>)]) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let file = std::fs::File::create(path).map_err(|e| err(&e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in files {
        zip.start_file(name.as_str(), options)
            .map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
