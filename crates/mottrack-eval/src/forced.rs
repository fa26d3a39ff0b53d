//! Forced pairs of a sparse bipartite matching problem: an edge that is the best of its row
//! and of its column, by enough over the second best of each, is in an optimal matching;
//! taking such edges out (and the other edges of their rows and columns), a few rounds in a
//! row, leaves a crowd's overlap graph in small pieces. Used by the per-frame matching
//! (which needs the pair to be in *every* optimal matching: a margin) and by Identity's id
//! matching (which needs only the value).

/// Rounds of forcing on what is left (each usually frees few more pairs).
const MAX_ROUNDS: usize = 4;
const NONE: u32 = u32::MAX;
const TAKEN: u32 = u32::MAX - 1;

/// Per row and per column: (best weight, second best weight, where the best is). Reused
/// across calls.
#[derive(Debug, Default)]
pub(crate) struct Tops<W> {
    rows: Vec<(W, W, u32)>,
    cols: Vec<(W, W, u32)>,
}

/// Takes the forced pairs out of `edges` (rows `< rows`, columns `< cols`, positive weights)
/// and calls `take` on each, in edge order within a round; the edges left touch none of
/// their rows or columns. `parts(e)` is an edge's (row, column, weight); `forced(w, row2,
/// col2)` says whether an edge of weight `w` that is the best of its row and of its column,
/// whose second best weights are `row2` and `col2`, is forced. Forced pairs of one round
/// share no row or column (each is the best of both). Returns whether any pair was taken.
pub(crate) fn take_forced_pairs<E, W: Copy + PartialOrd + Default>(
    tops: &mut Tops<W>,
    rows: usize,
    cols: usize,
    edges: &mut Vec<E>,
    parts: impl Fn(&E) -> (u32, u32, W),
    forced: impl Fn(W, W, W) -> bool,
    mut take: impl FnMut(&E),
) -> bool {
    let mut any = false;
    for _ in 0..MAX_ROUNDS {
        let zero = (W::default(), W::default(), NONE);
        tops.rows.clear();
        tops.rows.resize(rows, zero);
        tops.cols.clear();
        tops.cols.resize(cols, zero);
        for e in edges.iter() {
            let (r, c, w) = parts(e);
            for (top, at) in [(&mut tops.rows[r as usize], c), (&mut tops.cols[c as usize], r)] {
                // Selects rather than branches (the outcome is unpredictable).
                let (above_best, above_second) = (w > top.0, w > top.1);
                let second = if above_best {
                    top.0
                } else if above_second {
                    w
                } else {
                    top.1
                };
                *top = if above_best { (w, second, at) } else { (top.0, second, top.2) };
            }
        }
        let mut taken = false;
        for e in edges.iter() {
            let (r, c, w) = parts(e);
            let (row, col) = (tops.rows[r as usize], tops.cols[c as usize]);
            if row.2 == c && col.2 == r && forced(w, row.1, col.1) {
                take(e);
                // Mark the row and column (the tops of this round are read no more for them:
                // a forced pair is the only best of both).
                tops.rows[r as usize].2 = TAKEN;
                tops.cols[c as usize].2 = TAKEN;
                taken = true;
            }
        }
        if !taken {
            break;
        }
        any = true;
        let (row_top, col_top) = (&tops.rows, &tops.cols);
        edges.retain(|e| {
            let (r, c, _) = parts(e);
            row_top[r as usize].2 != TAKEN && col_top[c as usize].2 != TAKEN
        });
        if edges.is_empty() {
            break;
        }
    }
    any
}
