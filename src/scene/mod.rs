//! Scenes: from a pbrt-v4 (`.pbrt`) or Mitsuba 3 (`.xml`) scene file, the samplers that scene
//! uses, at its own parameters, as a suite that `hatbox run` executes.
//!
//! Data flows one way: a reader ([`pbrt`] or [`mitsuba`]) turns the file into [`SceneFacts`]
//! (what the scene asks of a renderer's samplers, each need with the file and line that made
//! it); [`plan`] turns the facts into a [`plan::ScenePlan`] (one check per distinct need, and
//! the constructs not tested with their reasons); [`emit`] writes that plan as a suite's TOML,
//! which [`crate::suite::parse_str`] reads back, so a scene runs through exactly the path of a
//! suite file.

pub mod emit;
pub mod mitsuba;
pub mod pbrt;
pub(crate) mod pbrt_lexer;
pub(crate) mod pbrt_needs;
pub(crate) mod pbrt_params;
pub mod plan;
pub(crate) mod transform;

use crate::error::HatboxError;
use crate::geometry::Vec3;
use std::path::{Path, PathBuf};

/// Largest scene file read (a scene of meshes given inline can be large; the planner reads
/// only the directives).
pub const MAX_SCENE_BYTES: u64 = 256 << 20;

/// Where in which file a construct is: 1-based line and column (in characters).
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub struct Source {
    /// The file, as reached from the scene given (an included file's path joins the
    /// including file's directory).
    pub file: PathBuf,
    /// 1-based line.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
}

impl Source {
    /// `file:line`, the citation a planned check carries.
    pub fn cite(&self) -> String {
        format!("{}:{}", self.file.display(), self.line)
    }

    /// An input error at this place: `FILE: line L, column C: message`.
    pub fn error(&self, message: impl Into<String>) -> HatboxError {
        HatboxError::input(
            &self.file,
            format!("line {}, column {}", self.line, self.column),
            message,
        )
    }
}

/// The parametrization an environment-map image is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum ImageLayout {
    /// pbrt-v4's `ImageInfiniteLight`: Clarberg's equal-area octahedral square (pbrt-v4,
    /// src/pbrt/lights.cpp, `EqualAreaSquareToSphere` of the image's (u, v)).
    EqualAreaOctahedral,
    /// Mitsuba 3's `envmap` emitter: latitude-longitude (Mitsuba 3 plugin docs, *Environment
    /// emitter (envmap)*).
    LatLong,
}

/// One thing a scene asks a renderer to sample.
#[derive(Clone, Debug, PartialEq)]
pub enum NeedKind {
    /// Importance sampling of an environment image in its layout; the image's path, resolved
    /// against the scene file's directory.
    Envmap {
        /// The image file.
        image: PathBuf,
        /// Its parametrization.
        layout: ImageLayout,
    },
    /// A spherical area light of world-space `radius` centred at `center`: its subtended cone
    /// is sampled from the points the scene implies ([`SceneFacts::viewpoints`]).
    SphereLight {
        /// World-space centre.
        center: Vec3<f64>,
        /// World-space radius.
        radius: f64,
    },
    /// A spot light's cone of half-angle `theta_max` radians.
    Spot {
        /// The cone's half-angle.
        theta_max: f64,
    },
    /// GGX (Trowbridge-Reitz) microfacet normals at `alpha` (already remapped from roughness
    /// where the scene format does so), and the visible normals.
    Ggx {
        /// The GGX width.
        alpha: f64,
    },
    /// A Lambertian surface: cosine-weighted hemisphere sampling.
    Diffuse,
    /// A medium's Henyey-Greenstein phase function at asymmetry `g`.
    HenyeyGreenstein {
        /// Mean cosine of the scattering angle.
        g: f64,
    },
}

/// A need and the construct that made it.
#[derive(Clone, Debug, PartialEq)]
pub struct Need {
    /// What is to be sampled.
    pub kind: NeedKind,
    /// The directive or element that needs it.
    pub source: Source,
}

/// A construct the planner read but does not test, and why.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct NotTested {
    /// The construct, in the scene format's words (`LightSource "point"`).
    pub construct: String,
    /// Why no check covers it.
    pub reason: String,
    /// Where it is.
    pub source: Source,
}

/// A point a light is seen or sampled from.
#[derive(Clone, Debug, PartialEq)]
pub struct Viewpoint {
    /// The point, in world space.
    pub point: Vec3<f64>,
    /// What it is: `camera`, or the shape (`sphere`, `trianglemesh` ...).
    pub what: String,
    /// The index in [`SceneFacts::needs`] of the sphere light this is the centre of, so that
    /// a light is not measured from itself.
    pub light: Option<usize>,
    /// Where it is defined.
    pub source: Source,
}

/// What a scene file asks of its renderer's samplers.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneFacts {
    /// The scene file given.
    pub file: PathBuf,
    /// Every need, in file order.
    pub needs: Vec<Need>,
    /// Points a light is seen or sampled from: the camera and the centres of the scene's
    /// shapes.
    pub viewpoints: Vec<Viewpoint>,
    /// Constructs read but not tested.
    pub not_tested: Vec<NotTested>,
}

/// Includes nested deeper than this are refused (a file that includes itself).
pub const MAX_INCLUDE_DEPTH: usize = 32;

/// An error at `at` (the include directive) when an include at `depth` nests too deep.
pub fn check_include_depth(depth: usize, at: Option<&Source>) -> Result<(), HatboxError> {
    if depth <= MAX_INCLUDE_DEPTH {
        return Ok(());
    }
    Err(at.cloned().unwrap_or_default().error(format!(
        "includes nest deeper than {MAX_INCLUDE_DEPTH} (does a file include itself?)"
    )))
}

impl SceneFacts {
    /// No facts yet about the scene `file`.
    pub fn new(file: &Path) -> SceneFacts {
        SceneFacts {
            file: file.to_path_buf(),
            ..SceneFacts::default()
        }
    }

    /// Records a construct as not tested.
    pub fn skip(&mut self, construct: impl Into<String>, reason: impl Into<String>, at: &Source) {
        self.not_tested.push(NotTested {
            construct: construct.into(),
            reason: reason.into(),
            source: at.clone(),
        });
    }

    /// Records a need.
    pub fn need(&mut self, kind: NeedKind, at: &Source) {
        self.needs.push(Need {
            kind,
            source: at.clone(),
        });
    }
}

/// Reads a scene file by its extension: `.pbrt` (pbrt-v4) or `.xml` (Mitsuba 3).
pub fn load(path: &Path) -> Result<SceneFacts, HatboxError> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("pbrt") => pbrt::load(path),
        Some("xml") => mitsuba::load(path),
        _ => Err(HatboxError::input(
            path,
            "name",
            "expected a pbrt-v4 scene (.pbrt) or a Mitsuba 3 scene (.xml)",
        )),
    }
}

/// The text of a scene file, at most [`MAX_SCENE_BYTES`]; `at` names the directive that
/// asked for it (an `Include`), so that an unreadable file is reported where it was named.
pub fn read_text(path: &Path, at: Option<&Source>) -> Result<String, HatboxError> {
    let fail = |message: String| match at {
        Some(s) => s.error(format!("{}: {message}", path.display())),
        None => HatboxError::input(path, "file", message),
    };
    let meta = std::fs::metadata(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    if meta.len() > MAX_SCENE_BYTES {
        return Err(fail(format!(
            "{} bytes, more than the {MAX_SCENE_BYTES} a scene file may have",
            meta.len()
        )));
    }
    let bytes = std::fs::read(path).map_err(|e| fail(format!("cannot read: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        let ok = e.utf8_error().valid_up_to();
        let text = String::from_utf8_lossy(&e.as_bytes()[..ok]).into_owned();
        let (line, column) = crate::suite::parse::line_col(&text, ok);
        HatboxError::input(
            path,
            format!("line {line}, column {column}"),
            "not UTF-8 text",
        )
    })
}
