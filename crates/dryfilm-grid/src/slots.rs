//! Sparse contact histories: a slot per item, the values only for the items
//! that hold one.
//!
//! A contact law's history can be hundreds of bytes (the MDR springs and a
//! bridge: 216 bytes), but most listed pairs and most spheres' substrate
//! contacts are out of range at any one step. [`SlotStore`] keeps a `u32`
//! slot per item (a listed pair, a sphere's wall contact) and the
//! histories themselves in one small arena (a `Vec` and a free list) per
//! block of [`SLOT_BLOCK`] consecutive *owners* (a pair's owner is its smaller
//! storage index, the row of the pair list; a sphere owns its wall
//! contact). The parallel loops cut their work at block boundaries, so each
//! task allocates and frees in its own blocks, without locks or `unsafe`.
//! Where a history is stored never changes what it holds: forces do not
//! depend on the slots, the thread count or the block size.

use dryfilm_core::History;

/// Owners per block of [`SlotStore`]; parallel loops that use the store
/// split their owners at multiples of it.
pub const SLOT_BLOCK: usize = 8;

/// The slot of an item without a history (its history is `Default`).
const NO_SLOT: u32 = u32::MAX;

/// Number of blocks for `owners` owners.
#[inline]
fn blocks_for(owners: usize) -> usize {
    owners.div_ceil(SLOT_BLOCK)
}

/// The histories of one block's items: `items[slot]`, the freed slots in
/// `free` (reused last in, first out).
#[derive(Debug, Clone, Default)]
struct Block<H> {
    items: Vec<H>,
    free: Vec<u32>,
}

impl<H: Copy> Block<H> {
    /// Stores `h` in a freed slot, or in a new one. A full block grows by one
    /// entry rather than doubling: a block holds a few dozen contacts at
    /// most and gains them one at a time (freed slots are reused first), so
    /// doubling would leave a third of the memory unused on average, while a
    /// reallocation of a few kB per new contact costs nothing next to the
    /// contacts' evaluations.
    #[inline]
    fn insert(&mut self, h: H) -> u32 {
        if let Some(s) = self.free.pop() {
            self.items[s as usize] = h;
            return s;
        }
        if self.items.len() == self.items.capacity() {
            self.items.reserve_exact(1);
        }
        self.items.push(h);
        (self.items.len() - 1) as u32
    }
    #[inline]
    fn remove(&mut self, s: u32) {
        self.free.push(s);
    }
    fn len(&self) -> usize {
        self.items.len() - self.free.len()
    }
    fn clear(&mut self) {
        self.items.clear();
        self.free.clear();
    }
}

/// Histories of `items` items whose owners are `0..owners` (see the
/// [module docs](self)). An item without a slot has the `Default` history.
#[derive(Debug, Clone, Default)]
pub struct SlotStore<H> {
    slots: Vec<u32>,
    blocks: Vec<Block<H>>,
}

impl<H: History> SlotStore<H> {
    /// `items` items, every history `Default`, owners `0..owners`.
    #[must_use]
    pub fn new(items: usize, owners: usize) -> Self {
        Self { slots: vec![NO_SLOT; items], blocks: (0..blocks_for(owners)).map(|_| Block::default()).collect() }
    }

    /// Number of items.
    #[must_use]
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there are no items.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Number of stored histories (items that hold a slot).
    #[must_use]
    pub fn stored(&self) -> usize {
        self.blocks.iter().map(Block::len).sum()
    }

    /// The history of `item`, owned by `owner` (`Default` without a slot).
    #[must_use]
    pub fn get(&self, item: usize, owner: usize) -> H {
        match self.slots[item] {
            NO_SLOT => H::default(),
            s => self.blocks[owner / SLOT_BLOCK].items[s as usize],
        }
    }

    /// The stored history of `item` (owned by `owner`), `None` without a slot.
    #[must_use]
    pub fn stored_ref(&self, item: usize, owner: usize) -> Option<&H> {
        match self.slots[item] {
            NO_SLOT => None,
            s => Some(&self.blocks[owner / SLOT_BLOCK].items[s as usize]),
        }
    }

    /// Sets the history of `item` (owned by `owner`): stored when it is not
    /// `Default`, else the slot is freed.
    pub fn set(&mut self, item: usize, owner: usize, h: H) {
        self.view().set(item, owner, h);
    }

    /// Every history back to `Default`; the item count stays.
    pub fn clear(&mut self) {
        self.slots.fill(NO_SLOT);
        for b in &mut self.blocks {
            b.clear();
        }
    }

    /// A splittable mutable view for the parallel loops.
    pub fn view(&mut self) -> SlotsMut<'_, H> {
        SlotsMut { item0: 0, block0: 0, slots: &mut self.slots, blocks: &mut self.blocks }
    }
}

/// Mutable view of the items `item0..` and the blocks `block0..` of a
/// [`SlotStore`] ([`SlotStore::view`], [`split`](Self::split)). Item and
/// owner indices are those of the whole store.
#[derive(Debug)]
pub struct SlotsMut<'a, H> {
    item0: usize,
    block0: usize,
    slots: &'a mut [u32],
    blocks: &'a mut [Block<H>],
}

impl<'a, H: History> SlotsMut<'a, H> {
    /// Splits before item `item` and owner `owner` (store indices; `owner`
    /// a multiple of [`SLOT_BLOCK`], every item before `item` owned by an
    /// owner before `owner` and every later one by one from `owner` on).
    ///
    /// # Panics
    /// If `owner` is not a multiple of [`SLOT_BLOCK`] or either index lies
    /// outside the view (a caller's bug, not user input).
    #[must_use]
    pub fn split(self, item: usize, owner: usize) -> (Self, Self) {
        assert!(owner.is_multiple_of(SLOT_BLOCK), "slot store split at owner {owner}: not a multiple of {SLOT_BLOCK}");
        let (s0, s1) = self.slots.split_at_mut(item - self.item0);
        let (b0, b1) = self.blocks.split_at_mut(owner / SLOT_BLOCK - self.block0);
        (
            SlotsMut { item0: self.item0, block0: self.block0, slots: s0, blocks: b0 },
            SlotsMut { item0: item, block0: owner / SLOT_BLOCK, slots: s1, blocks: b1 },
        )
    }

    /// Runs `f` on the history of `item` (owned by `owner`): the stored one,
    /// or a `Default` one for an item without a slot. `f` returns whether
    /// the item stays in range: then the history is kept, else the slot is
    /// freed (the history is `Default` again). An item without a slot gets
    /// one only when `f` leaves its history other than `Default` (the two
    /// read the same): a sphere inside the substrate's double layer but
    /// out of contact, or a pair whose law has not touched its history,
    /// holds no slot. A stored history keeps its slot until its item
    /// leaves range, even if `f` sets it back to `Default`: that saves a
    /// comparison of every stored history at every step.
    #[inline(always)]
    pub fn with<R>(&mut self, item: usize, owner: usize, f: impl FnOnce(&mut H) -> (bool, R)) -> R {
        let slot = &mut self.slots[item - self.item0];
        let block = &mut self.blocks[owner / SLOT_BLOCK - self.block0];
        // one call site of `f`, so that the compiler inlines it (with two,
        // one per branch, it keeps the law out of line and spills around it)
        let mut fresh: Option<H> = None;
        let h = if *slot == NO_SLOT { fresh.insert(H::default()) } else { &mut block.items[*slot as usize] };
        let (keep, r) = f(h);
        match fresh {
            Some(h) => {
                if keep && h != H::default() {
                    *slot = block.insert(h);
                }
            }
            None => {
                if !keep {
                    block.remove(*slot);
                    *slot = NO_SLOT;
                }
            }
        }
        r
    }

    /// Frees the slot of `item` (owned by `owner`), if any: its history is
    /// `Default` again.
    #[inline(always)]
    pub fn release(&mut self, item: usize, owner: usize) {
        let slot = &mut self.slots[item - self.item0];
        if *slot != NO_SLOT {
            self.blocks[owner / SLOT_BLOCK - self.block0].remove(*slot);
            *slot = NO_SLOT;
        }
    }

    /// Sets the history of `item` (owned by `owner`): stored when it is not
    /// `Default`, else the slot is freed.
    pub fn set(&mut self, item: usize, owner: usize, h: H) {
        let keep = h != H::default();
        self.with(item, owner, |s| {
            *s = h;
            (keep, ())
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_are_reused_and_values_survive_splits() {
        // 20 items owned by owners 0..20 (one each), values i + 1
        let mut st = SlotStore::<u64>::new(20, 20);
        for i in 0..20 {
            st.set(i, i, i as u64 + 1);
        }
        assert_eq!(st.stored(), 20);
        {
            let (mut a, mut b) = st.view().split(8, 8);
            // in a's range: item 3 leaves range, item 5 is updated in place
            let r = a.with(3, 3, |h| (false, *h));
            assert_eq!(r, 4);
            a.with(5, 5, |h| {
                *h += 100;
                (true, ())
            });
            b.release(15, 15);
            b.release(15, 15); // a second release of a freed slot does nothing
        }
        assert!(st.stored_ref(15, 15).is_none() && st.stored_ref(16, 16) == Some(&17));
        assert_eq!(st.stored(), 18);
        assert_eq!((st.get(3, 3), st.get(5, 5), st.get(15, 15), st.get(19, 19)), (0, 106, 0, 20));
        // a new history takes a freed slot of its own block, not a new one
        let cap = st.blocks[0].items.capacity();
        st.set(3, 3, 7);
        assert_eq!((st.get(3, 3), st.blocks[0].items.capacity()), (7, cap));
        // Default frees
        st.set(5, 5, 0);
        assert!(st.stored_ref(5, 5).is_none());
        st.clear();
        assert_eq!((st.stored(), st.len(), st.get(19, 19)), (0, 20, 0));
    }

    #[test]
    fn an_item_in_range_with_a_default_history_stores_nothing() {
        let mut st = SlotStore::<u64>::new(4, 4);
        let mut v = st.view();
        // in range, the law leaves the history Default: no slot
        assert_eq!(v.with(1, 1, |h| (true, *h)), 0);
        assert_eq!(st.stored(), 0);
        // in range and changed: stored
        st.view().with(1, 1, |h| {
            *h = 5;
            (true, ())
        });
        assert_eq!((st.stored(), st.get(1, 1)), (1, 5));
        // kept while in range and not Default
        st.view().with(1, 1, |h| (true, *h));
        assert_eq!((st.stored(), st.get(1, 1)), (1, 5));
        // set back to Default in range: still stored, until out of range
        st.view().with(1, 1, |h| {
            *h = 0;
            (true, ())
        });
        assert_eq!((st.stored(), st.get(1, 1)), (1, 0));
        st.view().with(1, 1, |_| (false, ()));
        assert_eq!((st.stored(), st.get(1, 1)), (0, 0));
    }

    #[test]
    fn a_full_block_grows_by_one_not_by_doubling() {
        // 40 items all owned by owner 0 (one block)
        let mut st = SlotStore::<u64>::new(40, 1);
        for i in 0..40 {
            st.set(i, 0, 1);
            let (len, cap) = (st.blocks[0].len(), st.blocks[0].items.capacity());
            assert_eq!(cap, len, "{len} stored, capacity {cap}");
        }
    }

    #[test]
    #[should_panic(expected = "not a multiple")]
    fn a_split_inside_a_block_is_refused() {
        let mut st = SlotStore::<u64>::new(20, 20);
        let _ = st.view().split(5, 5);
    }
}
