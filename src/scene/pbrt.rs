//! The pbrt-v4 scene reader: walks the directives of a `.pbrt` file (and the files it
//! `Include`s or `Import`s, each resolved against the including file's directory), keeping
//! the graphics state pbrt-v4 keeps (the current transform, material, area light and the
//! `AttributeBegin` / `AttributeEnd` stack; pbrt-v4 book, appendix C, and
//! <https://pbrt.org/fileformat-v4>), and records what the scene's lights, materials and
//! media need (`pbrt_needs`).
//!
//! Every pbrt-v4 directive is understood. Those that sample no direction (`Film`, `Sampler`,
//! `Integrator`, `PixelFilter`, `Accelerator`, `ColorSpace`, `Option`, `Attribute`,
//! `Texture`, `ObjectBegin` / `ObjectEnd` / `ObjectInstance`, `TransformTimes`,
//! `ActiveTransform`) are read and need nothing. A word that is not a directive is an error at
//! its line and column.

use super::pbrt_lexer::{tokenize, Token, TokenKind};
use super::pbrt_needs::{light_needs, material_needs, medium_needs, MaterialNeeds};
use super::pbrt_params::{self, Params};
use super::transform::Transform;
use super::{read_text, NeedKind, SceneFacts, Source, Viewpoint};
use crate::error::HatboxError;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every directive of pbrt-v4's scene format (pbrt-v4, src/pbrt/parser.cpp).
pub const DIRECTIVES: [&str; 40] = [
    "Accelerator",
    "ActiveTransform",
    "AreaLightSource",
    "Attribute",
    "AttributeBegin",
    "AttributeEnd",
    "Camera",
    "ColorSpace",
    "ConcatTransform",
    "CoordinateSystem",
    "CoordSysTransform",
    "Film",
    "Identity",
    "Import",
    "Include",
    "Integrator",
    "LightSource",
    "LookAt",
    "MakeNamedMaterial",
    "MakeNamedMedium",
    "Material",
    "MediumInterface",
    "NamedMaterial",
    "ObjectBegin",
    "ObjectEnd",
    "ObjectInstance",
    "Option",
    "PixelFilter",
    "ReverseOrientation",
    "Rotate",
    "Sampler",
    "Scale",
    "Shape",
    "Texture",
    "TransformBegin",
    "TransformEnd",
    "Transform",
    "TransformTimes",
    "Translate",
    "WorldBegin",
];

/// Reads a pbrt-v4 scene.
pub fn load(path: &Path) -> Result<SceneFacts, HatboxError> {
    let mut r = Reader {
        facts: SceneFacts::new(path),
        ..Reader::default()
    };
    r.file(path, None, 0)?;
    if let Some(open) = r.stack.last() {
        return Err(open
            .opened
            .error("this AttributeBegin has no AttributeEnd (expected one before the end)"));
    }
    Ok(r.facts)
}

/// The graphics state an `AttributeBegin` saves.
#[derive(Clone, Debug, Default)]
struct State {
    ctm: Transform,
    /// The current material's key in [`Reader::materials`]; `None`: pbrt-v4's default,
    /// `diffuse`.
    material: Option<String>,
    area_light: Option<Source>,
    opened: Source,
}

#[derive(Default)]
struct Reader {
    facts: SceneFacts,
    state: State,
    stack: Vec<State>,
    /// Materials by key: `#line:col@file` for `Material`, the name for `MakeNamedMaterial`.
    materials: BTreeMap<String, MaterialNeeds>,
    /// Materials whose needs were recorded (a shape used them).
    used_materials: BTreeSet<String>,
    media: BTreeMap<String, MaterialNeeds>,
    used_media: BTreeSet<String>,
    coordinate_systems: BTreeMap<String, Transform>,
    default_diffuse_used: bool,
    in_object: bool,
}

/// The tokens of one file and a cursor.
struct Cursor<'a> {
    tokens: &'a [Token],
    i: usize,
    file: &'a Path,
}

impl<'a> Cursor<'a> {
    fn here(&self, t: &Token) -> Source {
        t.source(self.file)
    }

    fn next(&mut self, directive: &Token, what: &str) -> Result<&'a Token, HatboxError> {
        let tokens: &'a [Token] = self.tokens;
        let t = tokens.get(self.i).ok_or_else(|| {
            self.here(directive)
                .error(format!("the file ends before {what}"))
        })?;
        self.i += 1;
        Ok(t)
    }

    fn number(&mut self, directive: &Token, what: &str) -> Result<f64, HatboxError> {
        let t = self.next(directive, what)?;
        match t.kind {
            TokenKind::Number(x) => Ok(x),
            _ => Err(t
                .source(self.file)
                .error(format!("expected {what} (a number), got {}", t.describe()))),
        }
    }

    fn numbers<const N: usize>(
        &mut self,
        directive: &Token,
        what: &str,
    ) -> Result<[f64; N], HatboxError> {
        let bracket = matches!(self.tokens.get(self.i), Some(t) if t.kind == TokenKind::Open);
        if bracket {
            self.i += 1;
        }
        let mut out = [0.0; N];
        for x in out.iter_mut() {
            *x = self.number(directive, what)?;
        }
        if bracket {
            let t = self.next(directive, "']'")?;
            if t.kind != TokenKind::Close {
                return Err(t.source(self.file).error(format!(
                    "expected ']' after {N} numbers, got {}",
                    t.describe()
                )));
            }
        }
        Ok(out)
    }

    fn string(&mut self, directive: &Token, what: &str) -> Result<(String, Source), HatboxError> {
        let t = self.next(directive, what)?;
        match &t.kind {
            TokenKind::Str(s) => Ok((s.clone(), t.source(self.file))),
            _ => Err(t.source(self.file).error(format!(
                "expected {what} (a quoted string), got {}",
                t.describe()
            ))),
        }
    }

    fn params(&mut self) -> Result<Params, HatboxError> {
        pbrt_params::parse(self.tokens, &mut self.i, self.file)
    }

    /// True when the next token is a quoted string (an optional positional argument).
    fn next_is_string(&self) -> bool {
        matches!(self.tokens.get(self.i), Some(Token { kind: TokenKind::Str(s), .. }) if !s.contains(' '))
    }
}

impl Reader {
    fn file(&mut self, path: &Path, at: Option<&Source>, depth: usize) -> Result<(), HatboxError> {
        super::check_include_depth(depth, at)?;
        let text = read_text(path, at)?;
        let tokens = tokenize(&text, path)?;
        let mut c = Cursor {
            tokens: &tokens,
            i: 0,
            file: path,
        };
        while let Some(t) = c.tokens.get(c.i) {
            c.i += 1;
            let TokenKind::Word(name) = &t.kind else {
                return Err(c.here(t).error(format!(
                    "expected a directive (Shape, LightSource, Material, ...), got {}",
                    t.describe()
                )));
            };
            self.directive(name, t, &mut c, depth)?;
        }
        Ok(())
    }

    fn directive(
        &mut self,
        name: &str,
        t: &Token,
        c: &mut Cursor,
        depth: usize,
    ) -> Result<(), HatboxError> {
        let at = c.here(t);
        match name {
            "WorldBegin" => {
                self.coordinate_systems
                    .insert("world".into(), Transform::identity());
                self.state.ctm = Transform::identity();
            }
            "AttributeBegin" | "TransformBegin" => {
                let mut saved = self.state.clone();
                saved.opened = at;
                self.stack.push(saved);
            }
            "AttributeEnd" | "TransformEnd" => {
                let saved = self
                    .stack
                    .pop()
                    .ok_or_else(|| at.error(format!("{name} without a matching AttributeBegin")))?;
                // pbrt-v4 reads the deprecated TransformBegin / TransformEnd as AttributeBegin /
                // AttributeEnd (src/pbrt/parser.cpp).
                self.state = saved;
            }
            "Identity" => self.state.ctm = Transform::identity(),
            "Translate" => {
                let d = c.numbers::<3>(t, "Translate's x y z")?;
                self.concat(Transform::translate(d));
            }
            "Scale" => {
                let s = c.numbers::<3>(t, "Scale's x y z")?;
                self.concat(Transform::scale(s));
            }
            "Rotate" => {
                let [a, x, y, z] = c.numbers::<4>(t, "Rotate's angle x y z")?;
                self.concat(Transform::rotate(a, [x, y, z]));
            }
            "LookAt" => {
                let v = c.numbers::<9>(t, "LookAt's eye, look and up")?;
                let m = Transform::look_at([v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]])
                    .ok_or_else(|| {
                        at.error("LookAt: the eye is the look point, or up is parallel to the view direction")
                    })?;
                self.concat(m);
            }
            "Transform" | "ConcatTransform" => {
                let m = Transform::from_column_major(&c.numbers::<16>(t, "16 matrix entries")?);
                if name == "Transform" {
                    self.state.ctm = m;
                } else {
                    self.concat(m);
                }
            }
            "CoordinateSystem" => {
                let (n, _) = c.string(t, "the coordinate system's name")?;
                self.coordinate_systems.insert(n, self.state.ctm);
            }
            "CoordSysTransform" => {
                let (n, s) = c.string(t, "the coordinate system's name")?;
                self.state.ctm = *self.coordinate_systems.get(&n).ok_or_else(|| {
                    s.error(format!(
                        "no coordinate system named \"{n}\" is defined before this"
                    ))
                })?;
            }
            "ActiveTransform" => {
                let w = c.next(t, "All, StartTime or EndTime")?;
                if !matches!(&w.kind, TokenKind::Word(x) if ["All", "StartTime", "EndTime"].contains(&x.as_str()))
                {
                    return Err(c.here(w).error(format!(
                        "expected All, StartTime or EndTime, got {}",
                        w.describe()
                    )));
                }
            }
            "TransformTimes" => {
                c.numbers::<2>(t, "the start and end times")?;
            }
            "ReverseOrientation" | "ObjectEnd" => self.in_object &= name != "ObjectEnd",
            "Camera" => {
                c.string(t, "the camera type")?;
                c.params()?;
                let world_from_camera = self.state.ctm.inverse().ok_or_else(|| {
                    at.error("the transform at Camera is singular (it has no inverse)")
                })?;
                self.coordinate_systems
                    .insert("camera".into(), world_from_camera);
                self.facts.viewpoints.push(Viewpoint {
                    point: world_from_camera.point([0.0; 3]),
                    what: "camera".into(),
                    light: None,
                    source: at,
                });
            }
            "Film" | "Sampler" | "Integrator" | "PixelFilter" | "Accelerator" | "Attribute" => {
                c.string(t, "its type")?;
                c.params()?;
            }
            "ColorSpace" | "ObjectInstance" => {
                c.string(t, "a name")?;
            }
            "ObjectBegin" => {
                c.string(t, "the object's name")?;
                self.in_object = true;
            }
            "Option" => {
                c.params()?;
            }
            "Texture" => {
                c.string(t, "the texture's name")?;
                c.string(t, "the texture's value type (float or spectrum)")?;
                c.string(t, "the texture's class")?;
                c.params()?;
            }
            "Include" | "Import" => {
                let (f, s) = c.string(t, "the file to include")?;
                let path = resolve(c.file, &f);
                self.file(&path, Some(&s), depth + 1)?;
            }
            "Material" => {
                let (ty, s) = c.string(t, "the material type")?;
                let p = c.params()?;
                let key = format!("#{}:{}@{}", at.line, at.column, at.file.display());
                let needs = material_needs(&ty, &p, &s, &self.materials)?;
                self.materials.insert(key.clone(), needs);
                self.state.material = Some(key);
            }
            "MakeNamedMaterial" => {
                let (n, _) = c.string(t, "the material's name")?;
                let p = c.params()?;
                let (ty, s) = p.string("type")?.ok_or_else(|| {
                    at.error(format!("MakeNamedMaterial \"{n}\" has no \"string type\""))
                })?;
                let needs = material_needs(&ty, &p, &s, &self.materials)?;
                self.materials.insert(n, needs);
            }
            "NamedMaterial" => {
                let (n, s) = c.string(t, "the material's name")?;
                if !self.materials.contains_key(&n) {
                    return Err(s.error(format!("no material named \"{n}\" is made before this")));
                }
                self.state.material = Some(n);
            }
            "MakeNamedMedium" => {
                let (n, _) = c.string(t, "the medium's name")?;
                let p = c.params()?;
                self.media.insert(n, medium_needs(&p, &at)?);
            }
            "MediumInterface" => {
                let (inside, s) = c.string(t, "the inside medium's name")?;
                let mut names = vec![(inside, s)];
                if c.next_is_string() {
                    names.push(c.string(t, "the outside medium's name")?);
                }
                for (n, s) in names {
                    self.use_medium(&n, &s)?;
                }
            }
            "LightSource" => {
                let (ty, s) = c.string(t, "the light type")?;
                let p = c.params()?;
                light_needs(&ty, &p, &s, c.file, &mut self.facts)?;
            }
            "AreaLightSource" => {
                c.string(t, "the area light type")?;
                c.params()?;
                self.state.area_light = Some(at);
            }
            "Shape" => {
                let (ty, s) = c.string(t, "the shape type")?;
                let p = c.params()?;
                self.shape(&ty, &p, &s)?;
            }
            _ => {
                return Err(at.error(format!(
                    "unknown directive '{name}'{}",
                    crate::error::nearest_name(name, &DIRECTIVES)
                        .map(|n| format!(" (did you mean '{n}'?)"))
                        .unwrap_or_default()
                )))
            }
        }
        Ok(())
    }

    fn concat(&mut self, m: Transform) {
        self.state.ctm = self.state.ctm.then_local(&m);
    }

    fn use_medium(&mut self, name: &str, at: &Source) -> Result<(), HatboxError> {
        if name.is_empty() {
            return Ok(());
        }
        let m = self
            .media
            .get(name)
            .ok_or_else(|| at.error(format!("no medium named \"{name}\" is made before this")))?;
        if self.used_media.insert(name.to_string()) {
            m.record(&mut self.facts);
        }
        Ok(())
    }

    /// A shape: the material it is drawn with, the area light it carries, and its centre as
    /// a viewpoint.
    fn shape(&mut self, ty: &str, p: &Params, at: &Source) -> Result<(), HatboxError> {
        if let Some(key) = self.state.material.clone() {
            if self.used_materials.insert(key.clone()) {
                self.materials[&key].record(&mut self.facts);
            }
        } else if !self.default_diffuse_used {
            self.default_diffuse_used = true;
            self.facts.need(NeedKind::Diffuse, at);
        }
        let ctm = self.state.ctm;
        let center = match ty {
            "sphere" | "disk" | "cylinder" => Some(ctm.point([0.0; 3])),
            _ => p
                .numbers("P")
                .and_then(|(v, _)| centroid(&v))
                .map(|c| ctm.point(c)),
        };
        let mut light = None;
        if let Some(area) = self.state.area_light.clone() {
            if self.in_object {
                self.facts.skip(
                    format!("AreaLightSource on an instanced Shape \"{ty}\""),
                    "pbrt-v4 does not support area lights in object instances",
                    &area,
                );
            } else if ty != "sphere" {
                self.facts.skip(
                    format!("AreaLightSource on Shape \"{ty}\""),
                    "only a sphere's subtended cone is tested",
                    &area,
                );
            } else {
                let r = p.float("radius")?.map_or(1.0, |(r, _)| r);
                match ctm.uniform_scale() {
                    Some(s) if r > 0.0 => {
                        light = Some(self.facts.needs.len());
                        self.facts.need(
                            NeedKind::SphereLight {
                                center: ctm.point([0.0; 3]),
                                radius: r * s,
                            },
                            at,
                        );
                    }
                    _ => self.facts.skip(
                        "AreaLightSource on Shape \"sphere\"",
                        "the sphere is scaled unequally or has no positive radius: not a sphere's cone",
                        at,
                    ),
                }
            }
        }
        if let (Some(point), false) = (center, self.in_object) {
            self.facts.viewpoints.push(Viewpoint {
                point,
                what: ty.to_string(),
                light,
                source: at.clone(),
            });
        }
        Ok(())
    }
}

/// `name` relative to the directory of `including` (absolute names stay as they are).
pub fn resolve(including: &Path, name: &str) -> PathBuf {
    let p = Path::new(name);
    if p.is_absolute() {
        return p.to_path_buf();
    }
    including
        .parent()
        .map_or_else(|| p.to_path_buf(), |d| d.join(p))
}

/// The mean of a list of points `x y z x y z ...`.
fn centroid(v: &[f64]) -> Option<[f64; 3]> {
    let n = v.len() / 3;
    if n == 0 {
        return None;
    }
    let mut c = [0.0; 3];
    for p in v.chunks_exact(3) {
        for k in 0..3 {
            c[k] += p[k] / n as f64;
        }
    }
    Some(c)
}
