//! A derived function's parameter its expression does not read: `free(s)` was meant to test
//! shelf `s`, and tests a quantified one instead.
#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Shelves.
        type Shelf = { s1, s2 };
        /// Whether shelf `s` holds something.
        full(s: Shelf) -> bool = false;
    }
    action! {
        /// Fill `s`.
        fill(s: Shelf);
    }
    task! {
        /// Fill `s` if it is empty.
        stock(s: Shelf);
    }
    function! {
        /// Shelf `s` holds nothing.
        free(s: Shelf) -> bool = exists(|t: Shelf| full(t) == false);
    }
    method! {
        /// Fill it.
        m_stock(s: Shelf) for stock(s) pre: free(s) { fill(s) }
    }
}

fn main() {}
