#[rae_macros::domain]
mod d {
    state! {
        /// Kind 0.
        type K0 = 4096;
        /// Kind 1.
        type K1 = 4096;
        /// Kind 2.
        type K2 = 4096;
        /// Kind 3.
        type K3 = 4096;
        /// Kind 4.
        type K4 = 4096;
        /// Kind 5.
        type K5 = 4096;
        /// Kind 6.
        type K6 = 4096;
        /// Kind 7.
        type K7 = 4096;
        /// Kind 8.
        type K8 = 4096;
        /// Kind 9.
        type K9 = 4096;
        /// Kind 10.
        type K10 = 4096;
        /// Kind 11.
        type K11 = 4096;
        /// Kind 12.
        type K12 = 4096;
        /// Kind 13.
        type K13 = 4096;
        /// Kind 14.
        type K14 = 4096;
        /// Kind 15.
        type K15 = 4096;
        /// Kind 16.
        type K16 = 4096;
    }
}

fn main() {}
