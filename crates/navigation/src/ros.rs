//! The ROS map_server format: a YAML file naming an occupancy image (PGM P2/P5 or PNG) and how
//! to read it (<http://wiki.ros.org/map_server>, "Map format"; nav2's map_io reads the same).
//!
//! ```yaml
//! image: room.pgm          # relative to the YAML file's folder
//! resolution: 0.05         # m per pixel
//! origin: [-1.0, -1.0, 0.0] # the lower-left pixel's corner (x, y, yaw)
//! occupied_thresh: 0.65
//! free_thresh: 0.196
//! negate: 0
//! ```
//!
//! A pixel of grey level `x` (0–255; a colour pixel's channels averaged, alpha ignored) has
//! occupancy `p = (255 − x) / 255`, or `x / 255` with `negate: 1`; `p > occupied_thresh` is
//! occupied, `p < free_thresh` free, and anything between unknown (`mode: trinary`, the
//! default and the only mode read here). Occupied and unknown cells are obstacles of
//! [`FULL_HEIGHT`]. A non-zero yaw is refused (the grid is axis-aligned here), not ignored.

use crate::error::{ErrorKind, MapError};
use crate::grid::{FULL_HEIGHT, Grid, MAX_CELLS};
use shapeplan_problem::Limits;
use shapeplan_problem::input::{self, Kind};
use std::path::{Path, PathBuf};
use yaml_rust2::{Yaml, YamlLoader};

/// The fields of a map's YAML file.
#[derive(Clone, Debug, PartialEq)]
pub struct RosMeta {
    /// The image, as written (relative to the YAML file's folder unless absolute).
    pub image: String,
    /// m per pixel.
    pub resolution: f64,
    /// The lower-left pixel's corner and the yaw `[x, y, yaw]` (m, m, rad; yaw 0).
    pub origin: [f64; 3],
    /// Occupancy above which a pixel is occupied.
    pub occupied_thresh: f64,
    /// Occupancy below which a pixel is free.
    pub free_thresh: f64,
    /// Whether white is occupied.
    pub negate: bool,
}

fn missing(file: &str, field: &str) -> MapError {
    MapError::new(
        ErrorKind::Missing,
        file,
        field,
        "is required (ROS map_server format)",
    )
}

fn invalid(file: &str, field: &str, reason: impl Into<String>) -> MapError {
    MapError::new(ErrorKind::Invalid, file, field, reason)
}

fn number(y: &Yaml) -> Option<f64> {
    match y {
        Yaml::Real(_) => y.as_f64(),
        Yaml::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

const FIELDS: [&str; 7] = [
    "image",
    "resolution",
    "origin",
    "occupied_thresh",
    "free_thresh",
    "negate",
    "mode",
];

/// Parses a map's YAML text; `file` names it in errors.
pub fn parse_meta(text: &str, file: &str) -> Result<RosMeta, MapError> {
    let docs = YamlLoader::load_from_str(text)
        .map_err(|e| invalid(file, "(yaml)", format!("not YAML: {e}")))?;
    let Some(Yaml::Hash(h)) = docs.first() else {
        return Err(invalid(
            file,
            "(yaml)",
            "not a YAML mapping of the map's fields",
        ));
    };
    for key in h.keys() {
        let name = key.as_str().unwrap_or("?");
        if !FIELDS.contains(&name) {
            return Err(invalid(
                file,
                name,
                format!("unknown field; allowed: {}", FIELDS.join(", ")),
            ));
        }
    }
    let get = |k: &str| h.get(&Yaml::String(k.into()));
    let num = |k: &str| -> Result<f64, MapError> {
        let y = get(k).ok_or_else(|| missing(file, k))?;
        number(y)
            .filter(|v| v.is_finite())
            .ok_or_else(|| invalid(file, k, format!("{y:?} is not a finite number")))
    };
    let image = match get("image") {
        None => return Err(missing(file, "image")),
        Some(Yaml::String(s)) if !s.is_empty() => s.clone(),
        Some(y) => return Err(invalid(file, "image", format!("{y:?} is not a file name"))),
    };
    let resolution = num("resolution")?;
    if resolution <= 0.0 {
        return Err(invalid(
            file,
            "resolution",
            format!("{resolution} must be > 0 (m per pixel)"),
        ));
    }
    let origin = match get("origin") {
        None => return Err(missing(file, "origin")),
        Some(Yaml::Array(a)) if a.len() == 3 => {
            let mut o = [0.0; 3];
            for (k, y) in a.iter().enumerate() {
                o[k] = number(y).filter(|v| v.is_finite()).ok_or_else(|| {
                    invalid(
                        file,
                        "origin",
                        format!("element {k} ({y:?}) is not a finite number"),
                    )
                })?;
            }
            o
        }
        Some(_) => return Err(invalid(file, "origin", "must be [x, y, yaw]")),
    };
    if origin[2] != 0.0 {
        return Err(invalid(
            file,
            "origin",
            format!(
                "a yaw of {} rad is not supported: the grid is axis-aligned (rotate the image)",
                origin[2]
            ),
        ));
    }
    let occupied_thresh = num("occupied_thresh")?;
    let free_thresh = num("free_thresh")?;
    if !(0.0..=1.0).contains(&occupied_thresh) {
        return Err(invalid(
            file,
            "occupied_thresh",
            format!("{occupied_thresh} is not in [0, 1]"),
        ));
    }
    if !(0.0..=1.0).contains(&free_thresh) {
        return Err(invalid(
            file,
            "free_thresh",
            format!("{free_thresh} is not in [0, 1]"),
        ));
    }
    if free_thresh >= occupied_thresh {
        return Err(MapError::new(
            ErrorKind::Inconsistent,
            file,
            "free_thresh",
            format!("{free_thresh} must be below occupied_thresh ({occupied_thresh})"),
        ));
    }
    let negate = match get("negate") {
        None => return Err(missing(file, "negate")),
        Some(Yaml::Integer(0)) | Some(Yaml::Boolean(false)) => false,
        Some(Yaml::Integer(1)) | Some(Yaml::Boolean(true)) => true,
        Some(y) => return Err(invalid(file, "negate", format!("{y:?} must be 0 or 1"))),
    };
    match get("mode") {
        None => {}
        Some(Yaml::String(m)) if m == "trinary" => {}
        Some(y) => {
            return Err(invalid(
                file,
                "mode",
                format!("{y:?}: only trinary is read (occupied, free or unknown)"),
            ));
        }
    }
    Ok(RosMeta {
        image,
        resolution,
        origin,
        occupied_thresh,
        free_thresh,
        negate,
    })
}

/// A decoded grey image: `width × height` levels 0–255, row-major from the top row.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Pixels along a row.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// Grey levels, row-major from the top.
    pub grey: Vec<u8>,
}

fn check_size(file: &str, width: usize, height: usize) -> Result<(), MapError> {
    let cells = width.saturating_mul(height);
    if width == 0 || height == 0 || cells > MAX_CELLS {
        return Err(MapError::new(
            ErrorKind::Inconsistent,
            file,
            "size",
            format!("{width} × {height} pixels: a map has 1 to {MAX_CELLS} cells"),
        ));
    }
    Ok(())
}

/// Decodes a PGM (P2 or P5) or PNG occupancy image; `file` names it in errors.
pub fn decode_image(bytes: &[u8], file: &str) -> Result<Image, MapError> {
    match bytes {
        [b'P', b'2' | b'5', ..] => decode_pgm(bytes, file),
        [0x89, b'P', b'N', b'G', ..] => decode_png(bytes, file),
        _ => Err(invalid(file, "image", "not a PGM (P2, P5) or PNG image")),
    }
}

/// PGM (netpbm): a header of whitespace-separated `P2|P5 width height maxval` with `#`
/// comments, then the levels (ASCII for P2, one or two big-endian bytes for P5).
fn decode_pgm(bytes: &[u8], file: &str) -> Result<Image, MapError> {
    let bad =
        |field: &str, reason: String| MapError::new(ErrorKind::Inconsistent, file, field, reason);
    let mut pos = 2;
    let token = |pos: &mut usize| -> Option<u64> {
        loop {
            match bytes.get(*pos) {
                Some(b'#') => {
                    while bytes.get(*pos).is_some_and(|&c| c != b'\n') {
                        *pos += 1;
                    }
                }
                Some(c) if c.is_ascii_whitespace() => *pos += 1,
                _ => break,
            }
        }
        let start = *pos;
        while bytes.get(*pos).is_some_and(u8::is_ascii_digit) {
            *pos += 1;
        }
        std::str::from_utf8(&bytes[start..*pos]).ok()?.parse().ok()
    };
    let mut header = [0u64; 3];
    for (k, name) in ["width", "height", "maxval"].iter().enumerate() {
        header[k] = token(&mut pos).ok_or_else(|| {
            bad(
                name,
                format!("the PGM header's {name} is missing or not a number"),
            )
        })?;
    }
    let [w, h, maxval] = header;
    if !(1..=65535).contains(&maxval) {
        return Err(bad("maxval", format!("{maxval} is not in 1..=65535")));
    }
    let (width, height) = (
        usize::try_from(w).unwrap_or(usize::MAX),
        usize::try_from(h).unwrap_or(usize::MAX),
    );
    check_size(file, width, height)?;
    let n = width * height;
    let scale = |v: u64| -> u8 { ((v.min(maxval) * 255 + maxval / 2) / maxval) as u8 };
    let mut grey = Vec::with_capacity(n);
    if bytes[1] == b'2' {
        for k in 0..n {
            let v = token(&mut pos).ok_or_else(|| {
                bad(
                    "size",
                    format!("{width} × {height} pixels declared, {k} found"),
                )
            })?;
            if v > maxval {
                return Err(bad(
                    "maxval",
                    format!("pixel {k} is {v}, above maxval {maxval}"),
                ));
            }
            grey.push(scale(v));
        }
    } else {
        // One whitespace byte ends the header.
        pos += 1;
        let per = if maxval < 256 { 1 } else { 2 };
        let data = bytes.get(pos..).unwrap_or(&[]);
        if data.len() < n * per {
            return Err(bad(
                "size",
                format!(
                    "{width} × {height} pixels declared, {} bytes of pixels for {}",
                    data.len(),
                    n * per
                ),
            ));
        }
        for k in 0..n {
            let v = if per == 1 {
                u64::from(data[k])
            } else {
                u64::from(data[2 * k]) << 8 | u64::from(data[2 * k + 1])
            };
            grey.push(scale(v));
        }
    }
    Ok(Image {
        width,
        height,
        grey,
    })
}

fn decode_png(bytes: &[u8], file: &str) -> Result<Image, MapError> {
    let bad = |e: png::DecodingError| invalid(file, "image", format!("not a readable PNG: {e}"));
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = decoder.read_info().map_err(bad)?;
    let (w, h) = reader.info().size();
    let (width, height) = (w as usize, h as usize);
    check_size(file, width, height)?;
    let size = reader
        .output_buffer_size()
        .ok_or_else(|| invalid(file, "image", "too large to decode"))?;
    let mut buf = vec![0; size];
    let out = reader.next_frame(&mut buf).map_err(bad)?;
    let channels = out.color_type.samples();
    // Colour channels averaged; alpha (the last of 2 or 4 samples) ignored, as map_server does.
    let colours = if channels == 2 || channels == 4 {
        channels - 1
    } else {
        channels
    };
    let mut grey = Vec::with_capacity(width * height);
    for row in 0..height {
        let line = &buf[row * out.line_size..][..width * channels];
        for px in line.chunks_exact(channels) {
            let sum: u32 = px[..colours].iter().map(|&c| u32::from(c)).sum();
            grey.push(((sum + colours as u32 / 2) / colours as u32) as u8);
        }
    }
    Ok(Image {
        width,
        height,
        grey,
    })
}

/// The grid of a decoded image under `meta` (`image_file` names the image in errors).
pub fn grid_from(meta: &RosMeta, image: &Image, image_file: &str) -> Result<Grid, MapError> {
    let mut g = Grid::free(
        image.width,
        image.height,
        meta.resolution,
        [meta.origin[0], meta.origin[1]],
        image_file,
        "size",
    )?;
    for row in 0..image.height {
        // Image rows run from the top; grid rows from the bottom.
        let j = image.height - 1 - row;
        for i in 0..image.width {
            let x = f64::from(image.grey[row * image.width + i]);
            let p = if meta.negate {
                x / 255.0
            } else {
                (255.0 - x) / 255.0
            };
            if p >= meta.free_thresh {
                // Occupied (p > occupied_thresh) or unknown: not driven into.
                g.raise(i, j, FULL_HEIGHT);
            }
        }
    }
    Ok(g)
}

/// Where the image of a map's YAML file at `yaml` is: `image` relative to its folder.
pub fn image_path(yaml: &Path, image: &str) -> PathBuf {
    let p = Path::new(image);
    if p.is_absolute() {
        p.to_path_buf()
    } else {
        yaml.parent().unwrap_or(Path::new("")).join(p)
    }
}

/// Reads a ROS map: the YAML file at `yaml` and the image it names, through
/// [`shapeplan_problem::input`].
pub fn load(yaml: &Path, limits: &Limits) -> Result<Grid, MapError> {
    let file = yaml.display().to_string();
    let read_error =
        |e: input::InputError, field: &str| MapError::new(ErrorKind::Read, e.path, field, e.reason);
    let text = input::read(yaml, Kind::Map, limits).map_err(|e| read_error(e, "(file)"))?;
    let meta = parse_meta(&text, &file)?;
    let path = image_path(yaml, &meta.image);
    let bytes = input::read_binary(&path, Kind::Map, limits).map_err(|e| {
        MapError::new(
            ErrorKind::Read,
            file.clone(),
            "image",
            format!("{}: {}", e.path, e.reason),
        )
    })?;
    let image_file = path.display().to_string();
    let image = decode_image(&bytes, &image_file)?;
    grid_from(&meta, &image, &image_file)
}
