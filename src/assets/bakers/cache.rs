//! Baked maps kept on disk, so that a technique needing a map bakes it once per height
//! field and parameters, not once per run.
//!
//! Bakers that are about as quick as reading an entry back (`normal`) are not cached on
//! disk (`Baker::cached_on_disk`). The cache lives outside the source tree: `$RELIEFLAB_CACHE` if set (empty: off), else
//! `$XDG_CACHE_HOME/relieflab`, else `~/.cache/relieflab`. An entry is named by the BLAKE3
//! hash of the baker's name and version, its parameters, and the height field's size and
//! values, and holds a header, the texels and a BLAKE3 checksum of both. An entry that is
//! short, has another header or fails its checksum is baked again and rewritten, never
//! trusted; a cache that cannot be written only costs the time of baking.

use std::path::{Path, PathBuf};

use image::RgbaImage;

use super::{Baked, Baker, Progress};
use crate::assets::HeightMap;

const MAGIC: &[u8; 16] = b"relieflab-bake-1";

/// Where baked maps are kept (or nowhere).
#[derive(Debug, Clone)]
pub struct BakeCache {
    dir: Option<PathBuf>,
}

/// Where a bake came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    Baked,
    Cached,
    /// The entry was damaged; baked again and rewritten.
    Rebuilt,
}

impl BakeCache {
    /// The cache at its usual place (see [the module](self)).
    pub fn user() -> BakeCache {
        BakeCache { dir: crate::files::cache_dir() }
    }

    /// A cache in `dir`.
    pub fn at(dir: &Path) -> BakeCache {
        BakeCache { dir: Some(dir.to_path_buf()) }
    }

    /// No cache: always bake.
    pub fn none() -> BakeCache {
        BakeCache { dir: None }
    }

    /// The entry for `baker` on `height` with `params`.
    pub fn entry(&self, baker: &dyn Baker, height: &HeightMap, params: &[f32]) -> Option<PathBuf> {
        let dir = self.dir.as_ref().filter(|_| baker.cached_on_disk())?;
        let mut key = blake3::Hasher::new();
        key.update(baker.name().as_bytes());
        key.update(&baker.version().to_le_bytes());
        for p in params {
            key.update(&p.to_bits().to_le_bytes());
        }
        key.update(&height.width.to_le_bytes());
        key.update(&height.height.to_le_bytes());
        for v in &height.data {
            key.update(&v.to_bits().to_le_bytes());
        }
        let hex = key.finalize().to_hex();
        Some(dir.join(format!("{}-{}.bake", baker.name(), &hex[..32])))
    }

    /// The map from the cache, or baked (and stored) when it is missing or damaged.
    pub fn bake(
        &self,
        baker: &dyn Baker,
        height: &HeightMap,
        params: &[f32],
        progress: &Progress,
    ) -> (Baked, Source) {
        let Some(path) = self.entry(baker, height, params) else {
            return (baker.bake(height, params, progress), Source::Baked);
        };
        let source = match std::fs::read(&path) {
            Ok(bytes) => match decode(&bytes, height) {
                Some(baked) => return (baked, Source::Cached),
                None => Source::Rebuilt,
            },
            Err(_) => Source::Baked,
        };
        let baked = baker.bake(height, params, progress);
        // A cache that cannot be written only costs the next run a bake.
        let _ = store(&path, &baked);
        (baked, source)
    }
}

fn encode(baked: &Baked) -> Vec<u8> {
    let Baked::Rgba8(img) = baked;
    let mut bytes = MAGIC.to_vec();
    bytes.extend_from_slice(&img.width().to_le_bytes());
    bytes.extend_from_slice(&img.height().to_le_bytes());
    bytes.push(0); // texel format: RGBA8
    bytes.extend_from_slice(img.as_raw());
    let sum = blake3::hash(&bytes);
    bytes.extend_from_slice(sum.as_bytes());
    bytes
}

/// The entry's map, if it is whole and of `height`'s size.
fn decode(bytes: &[u8], height: &HeightMap) -> Option<Baked> {
    let body_len = bytes.len().checked_sub(32)?;
    let (body, sum) = bytes.split_at(body_len);
    if blake3::hash(body).as_bytes() != sum || !body.starts_with(MAGIC) {
        return None;
    }
    let rest = &body[MAGIC.len()..];
    let w = u32::from_le_bytes(rest.get(0..4)?.try_into().ok()?);
    let h = u32::from_le_bytes(rest.get(4..8)?.try_into().ok()?);
    if (w, h) != (height.width, height.height) || *rest.get(8)? != 0 {
        return None;
    }
    let texels = rest.get(9..)?;
    RgbaImage::from_raw(w, h, texels.to_vec()).map(Baked::Rgba8)
}

/// Writes the entry through the one writer (a temporary file renamed into place), so a
/// reader never sees half an entry.
fn store(path: &Path, baked: &Baked) -> Result<(), crate::files::OutputError> {
    crate::files::ensure_dir(path.parent().unwrap_or(Path::new(".")))?;
    crate::files::write_bytes(path, &encode(baked))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assets::bakers::cells::samples::random;
    use crate::assets::bakers::cone::Cone;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("relieflab-cache-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_second_bake_comes_from_the_cache_and_equals_the_first() {
        let dir = scratch("hit");
        let cache = BakeCache::at(&dir);
        let h = random(12, 10, 3);
        let (first, s1) = cache.bake(&Cone, &h, &[], &Progress::quiet());
        let (second, s2) = cache.bake(&Cone, &h, &[], &Progress::quiet());
        assert_eq!((s1, s2), (Source::Baked, Source::Cached));
        assert_eq!(first, second);
        // Another height field or another baker is another entry.
        let other = random(12, 10, 4);
        assert_ne!(cache.entry(&Cone, &h, &[]), cache.entry(&Cone, &other, &[]));
        let relaxed = crate::assets::bakers::relaxed_cone::RelaxedCone;
        assert_ne!(cache.entry(&Cone, &h, &[]), cache.entry(&relaxed, &h, &[]));
        // The normal map is quicker to bake than to read back: not kept on disk.
        let normal = crate::assets::bakers::normal::Normal;
        assert_eq!(cache.entry(&normal, &h, &[0.05]), None);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_damaged_entry_is_baked_again_and_rewritten() {
        let dir = scratch("damaged");
        let cache = BakeCache::at(&dir);
        let h = random(9, 14, 5);
        let (good, _) = cache.bake(&Cone, &h, &[], &Progress::quiet());
        let path = cache.entry(&Cone, &h, &[]).unwrap();
        let whole = std::fs::read(&path).unwrap();
        let damages: Vec<(&str, Vec<u8>)> = vec![
            ("one texel flipped", {
                let mut b = whole.clone();
                b[MAGIC.len() + 20] ^= 0x40;
                b
            }),
            ("cut short", whole[..whole.len() / 2].to_vec()),
            ("empty", Vec::new()),
            ("another file", b"not a bake at all".to_vec()),
        ];
        for (what, bytes) in damages {
            std::fs::write(&path, bytes).unwrap();
            let (again, source) = cache.bake(&Cone, &h, &[], &Progress::quiet());
            assert_eq!(source, Source::Rebuilt, "{what}");
            assert_eq!(again, good, "{what}");
            assert_eq!(std::fs::read(&path).unwrap(), whole, "{what}: the entry is rewritten whole");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
