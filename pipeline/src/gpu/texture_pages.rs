//! Paged textures: textures larger than the texture memory (a device's
//! binding, or `Option "limits" "texturememory"`) render at full
//! resolution from an atlas of pages loaded as lookups need them.
//!
//! **Layout** (`texture_pack::pack_layout`, read by `shaders/texture.wgsl`).
//! A paged texture's levels larger than one page are cut into tiles of
//! [`TILE_WIDTH`] x [`tile_height`] texels, each one page of
//! [`PAGE_WORDS`] words (the same for every format, so any page fits any
//! slot). Such a level's record is `[width, height, first page-table entry,
//! LEVEL_PAGED | tiles across]`; a page-table entry (in the texture table,
//! after the level records) is the texel word of the page's atlas slot, or
//! [`NOT_RESIDENT`]. The levels from the first that fits one page (the
//! tail, `levels >> 16` of the texture's record) are stored whole, so a
//! lookup always has a texel to give.
//!
//! **Residency.** Every fetch from a paged level sets the page's bit in the
//! frame's `texture_pages` bitmap (binding 32). A fetch from a page not
//! resident gives the tail level's texel at that place. After a bucket's
//! stages the host reads the bitmap ([`PageCache::admit`]): pages touched
//! but not resident are loaded into free slots or slots of pages this
//! bucket did not touch, and the bucket runs again, until every page it
//! touches is resident (at most `MAX_TEXTURE_ROUNDS` runs: new pages come
//! only where looked-up values move geometry or other lookups); the image
//! is then the bits of an unpaged render. When one bucket touches more
//! pages than the atlas holds, the missing pages of coarser levels are
//! loaded first (resident pages it touched stay), the bucket renders with
//! what fits, and a note says so.
//!
//! Where even the tails and the other textures pass the texture memory,
//! every texture is made smaller instead (`texture_pack::pack_within`).

use super::texture_pack::{
    pack, pack_layout, pack_within, packed_total, packed_words, TextureBuffers,
};
use crate::texture::Texture;
use glam::DMat4;

/// A page's width in texels.
pub const TILE_WIDTH: u32 = 64;
/// The words of one page (and one atlas slot): 32 KiB.
pub const PAGE_WORDS: u32 = 8192;
pub const PAGE_BYTES: u64 = PAGE_WORDS as u64 * 4;
/// Marks a paged level record (its last word).
pub const LEVEL_PAGED: u32 = 1 << 31;
/// A page-table entry of a page not in the atlas.
pub const NOT_RESIDENT: u32 = u32::MAX;
/// Textures of at most this many words are never paged.
const SMALL_WORDS: u64 = 4 * PAGE_WORDS as u64;
/// The fewest slots worth paging with.
const MIN_SLOTS: u64 = 16;

/// A page's height in texels, for `words` words per texel (1 or 2).
pub fn tile_height(words: u32) -> u32 {
    PAGE_WORDS / TILE_WIDTH / words.max(1)
}

/// Whether a `width` x `height` level fits one page.
pub fn fits_one_page(width: u32, height: u32, words: u32) -> bool {
    width <= TILE_WIDTH && height <= tile_height(words)
}

/// The pages of a `width` x `height` level.
pub fn page_count(width: u32, height: u32, words: u32) -> u64 {
    width.div_ceil(TILE_WIDTH) as u64 * height.div_ceil(tile_height(words)) as u64
}

/// The paged textures' pages, on the host, and where the GPU keeps them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PagedTexels {
    /// The texture-table word of the first page-table entry.
    pub table_start: u32,
    /// The texel word of the atlas's first slot (the whole texels' length).
    pub atlas_start: u32,
    /// The atlas's slots.
    pub slots: u32,
    /// Every page's words, [`PAGE_WORDS`] each, in page-table order.
    pub words: Vec<u32>,
    /// Each page's mip level.
    pub level: Vec<u8>,
}

impl PagedTexels {
    pub fn pages(&self) -> usize {
        self.level.len()
    }

    /// The words of `page`.
    pub fn page(&self, page: u32) -> &[u32] {
        let at = page as usize * PAGE_WORDS as usize;
        &self.words[at..at + PAGE_WORDS as usize]
    }

    /// The texel words the GPU's texel buffer holds: the whole texels and
    /// the atlas.
    pub fn texel_words(&self) -> u64 {
        self.atlas_start as u64 + self.slots as u64 * PAGE_WORDS as u64
    }

    /// The bitmap's words (one bit a page).
    pub fn bitmap_words(&self) -> usize {
        self.pages().div_ceil(32).max(1)
    }
}

/// Packs `textures` within `memory` bytes of texels: whole where they fit;
/// else the large images paged, with the room left as the atlas; else
/// (their tails and the other textures alone too large) made smaller, with
/// notes saying so.
pub fn pack_for(
    textures: &[Texture],
    camera_to_world: DMat4,
    memory: u64,
) -> (TextureBuffers, Vec<String>) {
    if (packed_total(textures) + 1) * 4 <= memory {
        return (pack(textures, camera_to_world), Vec::new());
    }
    let paged: Vec<bool> = textures
        .iter()
        .map(|t| t.shadow.is_none() && t.validate().is_ok() && packed_words(t) > SMALL_WORDS)
        .collect();
    let mut b = pack_layout(textures, camera_to_world, &paged, 1);
    if let Some(p) = b.paged.as_mut() {
        let room = memory.saturating_sub(p.atlas_start as u64 * 4) / PAGE_BYTES;
        if room >= MIN_SLOTS.min(p.pages() as u64) {
            p.slots = room.min(p.pages() as u64).min(u32::MAX as u64) as u32;
            return (b, Vec::new());
        }
    }
    pack_within(textures, camera_to_world, memory)
}

/// A scene's paged textures: their pages and which are resident.
#[derive(Clone, Debug)]
pub struct Paging {
    pub pages: PagedTexels,
    pub cache: PageCache,
}

/// Which page is in which slot of the atlas.
#[derive(Clone, Debug)]
pub struct PageCache {
    /// Each page's slot, or [`NOT_RESIDENT`].
    slot_of: Vec<u32>,
    /// Each slot's page, or [`NOT_RESIDENT`].
    page_in: Vec<u32>,
}

/// What [`PageCache::admit`] did.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Admission {
    /// The pages loaded, each into its slot: their words must be written.
    pub loaded: Vec<u32>,
    /// The touched pages passed the atlas: some stay out.
    pub overfull: bool,
    /// The pages touched that were not resident (before any loading).
    pub missing: usize,
}

impl PageCache {
    pub fn new(paged: &PagedTexels) -> PageCache {
        PageCache {
            slot_of: vec![NOT_RESIDENT; paged.pages()],
            page_in: vec![NOT_RESIDENT; paged.slots as usize],
        }
    }

    /// Makes the pages set in `touched` (one bit a page) resident where the
    /// atlas has room: free slots first, then those of pages not touched;
    /// when all do not fit, coarser levels first.
    pub fn admit(&mut self, paged: &PagedTexels, touched: &[u32]) -> Admission {
        self.admit_or_count(paged, touched, true)
    }

    /// What [`PageCache::admit`] would find, loading nothing.
    pub fn count(&mut self, paged: &PagedTexels, touched: &[u32]) -> Admission {
        self.admit_or_count(paged, touched, false)
    }

    fn admit_or_count(&mut self, paged: &PagedTexels, touched: &[u32], load: bool) -> Admission {
        let pages = self.slot_of.len();
        let is_touched = |p: usize| touched.get(p / 32).is_some_and(|w| w >> (p % 32) & 1 != 0);
        let mut missing: Vec<u32> = (0..pages)
            .filter(|&p| is_touched(p) && self.slot_of[p] == NOT_RESIDENT)
            .map(|p| p as u32)
            .collect();
        if missing.is_empty() {
            return Admission::default();
        }
        let needed = (0..pages).filter(|&p| is_touched(p)).count();
        let overfull = needed > self.page_in.len();
        let count = missing.len();
        if !load {
            return Admission {
                loaded: Vec::new(),
                overfull,
                missing: count,
            };
        }
        // slots to fill: free ones, then those of untouched pages
        let mut free: Vec<u32> = (0..self.page_in.len() as u32)
            .filter(|&s| self.page_in[s as usize] == NOT_RESIDENT)
            .collect();
        free.extend(
            (0..self.page_in.len() as u32)
                .filter(|&s| {
                    let p = self.page_in[s as usize];
                    p != NOT_RESIDENT && !is_touched(p as usize)
                })
                .rev(),
        );
        if overfull {
            // coarse first (a stable sort keeps page order within a level)
            missing.sort_by_key(|&p| std::cmp::Reverse(paged.level[p as usize]));
        }
        missing.truncate(free.len());
        for (&page, &slot) in missing.iter().zip(&free) {
            let old = self.page_in[slot as usize];
            if old != NOT_RESIDENT {
                self.slot_of[old as usize] = NOT_RESIDENT;
            }
            self.page_in[slot as usize] = page;
            self.slot_of[page as usize] = slot;
        }
        missing.sort_unstable();
        Admission {
            loaded: missing,
            overfull,
            missing: count,
        }
    }

    /// The page table's words: each page's slot's first texel word, or
    /// [`NOT_RESIDENT`].
    pub fn table(&self, paged: &PagedTexels) -> Vec<u32> {
        self.slot_of
            .iter()
            .map(|&s| match s {
                NOT_RESIDENT => NOT_RESIDENT,
                s => paged.atlas_start + s * PAGE_WORDS,
            })
            .collect()
    }

    /// The first texel word of `page`'s slot, if resident.
    pub fn texel_word(&self, paged: &PagedTexels, page: u32) -> Option<u32> {
        match self.slot_of.get(page as usize) {
            Some(&s) if s != NOT_RESIDENT => Some(paged.atlas_start + s * PAGE_WORDS),
            _ => None,
        }
    }

    /// Applies the cache to host copies of the buffers (the CPU reference
    /// and tests): the page table into `b.table`, the resident pages into
    /// `b.texels`, grown to hold the atlas.
    pub fn apply(&self, b: &mut TextureBuffers) {
        let Some(p) = b.paged.clone() else {
            return;
        };
        let start = p.table_start as usize;
        b.table[start..start + p.pages()].copy_from_slice(&self.table(&p));
        b.texels.resize(p.texel_words() as usize, 0);
        for page in 0..p.pages() as u32 {
            if let Some(at) = self.texel_word(&p, page) {
                let at = at as usize;
                b.texels[at..at + PAGE_WORDS as usize].copy_from_slice(p.page(page));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paged(levels: &[u8], slots: u32) -> PagedTexels {
        PagedTexels {
            table_start: 100,
            atlas_start: 10,
            slots,
            words: vec![0; levels.len() * PAGE_WORDS as usize],
            level: levels.to_vec(),
        }
    }

    fn bits(pages: &[u32]) -> Vec<u32> {
        let mut b = vec![0u32; 4];
        for &p in pages {
            b[p as usize / 32] |= 1 << (p % 32);
        }
        b
    }

    #[test]
    fn admitting_loads_what_is_touched_and_keeps_what_is_resident() {
        let p = paged(&[0; 40], 4);
        let mut c = PageCache::new(&p);
        let a = c.admit(&p, &bits(&[3, 33]));
        assert_eq!(a.loaded, vec![3, 33]);
        assert!(!a.overfull);
        assert_eq!(c.texel_word(&p, 3), Some(10));
        assert_eq!(c.texel_word(&p, 33), Some(10 + PAGE_WORDS));
        // resident already: nothing to do
        assert_eq!(c.admit(&p, &bits(&[3, 33])), Admission::default());
        // counting loads nothing
        let counted = c.count(&p, &bits(&[3, 5]));
        assert_eq!((counted.loaded.len(), counted.missing), (0, 1));
        assert_eq!(c.texel_word(&p, 5), None);
        // two more fill the atlas; a fifth takes the slot of a page the
        // bucket did not touch, never of one it did
        assert_eq!(c.admit(&p, &bits(&[3, 5, 6])).loaded, vec![5, 6]);
        let a = c.admit(&p, &bits(&[3, 5, 6, 7]));
        assert_eq!(a.loaded, vec![7]);
        assert_eq!(c.texel_word(&p, 33), None);
        for page in [3, 5, 6, 7] {
            assert!(c.texel_word(&p, page).is_some(), "page {page}");
        }
        let table = c.table(&p);
        assert_eq!(table[33], NOT_RESIDENT);
        assert_eq!(table[7], 10 + PAGE_WORDS);
    }

    #[test]
    fn an_overfull_bucket_gets_the_coarser_pages_first() {
        // pages 0-3 of level 0, 4-5 of level 1, 6 of level 2
        let p = paged(&[0, 0, 0, 0, 1, 1, 2], 3);
        let mut c = PageCache::new(&p);
        let a = c.admit(&p, &bits(&[0, 1, 2, 3, 4, 5, 6]));
        assert!(a.overfull);
        assert_eq!(a.loaded, vec![4, 5, 6]);
        // again: nothing can change (every resident page is touched)
        let a = c.admit(&p, &bits(&[0, 1, 2, 3, 4, 5, 6]));
        assert!(a.loaded.is_empty() && a.overfull);
    }

    #[test]
    fn tiles_are_a_page_in_every_format() {
        for words in [1, 2] {
            assert_eq!(TILE_WIDTH * tile_height(words) * words, PAGE_WORDS);
        }
        assert_eq!(page_count(65, 129, 1), 4);
        assert_eq!(page_count(64, 64, 2), 1);
        assert!(fits_one_page(64, 128, 1) && !fits_one_page(64, 128, 2));
    }
}
