//! The byte codec: a writer and a reader over fixed buffers, the [`Codec`] trait every field of a
//! message implements, and `tagged!`, which derives a tag byte's encode, decode and size from
//! one table.

use crate::acting::domain::Domain;
use crate::acting::platform::CommandId;

/// A domain whose tasks, commands and facts have a wire encoding (the macros generate it), so
/// its messages can cross a link. Every such domain is one.
pub trait WireDomain: Domain<Task: Codec, Command: Codec, Fact: Codec> {}

impl<D: Domain<Task: Codec, Command: Codec, Fact: Codec>> WireDomain for D {}

/// Writes bytes into a fixed buffer.
pub struct Writer<'a> {
    buf: &'a mut [u8],
    len: usize,
}

/// The buffer was too small for the message.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Full;

impl<'a> Writer<'a> {
    /// A writer at the start of `buf`.
    pub fn new(buf: &'a mut [u8]) -> Self {
        Writer { buf, len: 0 }
    }

    /// Bytes written so far.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether nothing was written.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends `bytes`.
    pub fn put(&mut self, bytes: &[u8]) -> Result<(), Full> {
        let end = self.len.checked_add(bytes.len()).ok_or(Full)?;
        self.buf
            .get_mut(self.len..end)
            .ok_or(Full)?
            .copy_from_slice(bytes);
        self.len = end;
        Ok(())
    }

    /// Appends one byte.
    pub fn u8(&mut self, v: u8) -> Result<(), Full> {
        self.put(&[v])
    }

    /// Appends a little-endian `u16`.
    pub fn u16(&mut self, v: u16) -> Result<(), Full> {
        self.put(&v.to_le_bytes())
    }

    /// Appends a little-endian `u32`.
    pub fn u32(&mut self, v: u32) -> Result<(), Full> {
        self.put(&v.to_le_bytes())
    }
}

/// Reads bytes from a slice; every read past the end is `None`.
pub struct Reader<'a> {
    buf: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader of `buf`.
    pub fn new(buf: &'a [u8]) -> Self {
        Reader { buf }
    }

    /// Bytes left.
    pub fn remaining(&self) -> usize {
        self.buf.len()
    }

    /// The next `n` bytes.
    pub fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        if n > self.buf.len() {
            return None;
        }
        let (head, tail) = self.buf.split_at(n);
        self.buf = tail;
        Some(head)
    }

    /// The next byte, left unread.
    pub fn peek(&self) -> Option<u8> {
        self.buf.first().copied()
    }

    /// The next `N` bytes, as an array: one length test, no index checks after it.
    pub fn array<const N: usize>(&mut self) -> Option<[u8; N]> {
        let (head, tail) = self.buf.split_first_chunk::<N>()?;
        self.buf = tail;
        Some(*head)
    }

    /// The next byte.
    pub fn u8(&mut self) -> Option<u8> {
        let (&b, tail) = self.buf.split_first()?;
        self.buf = tail;
        Some(b)
    }

    /// The next little-endian `u16`.
    pub fn u16(&mut self) -> Option<u16> {
        self.array().map(u16::from_le_bytes)
    }

    /// The next little-endian `u32`.
    pub fn u32(&mut self) -> Option<u32> {
        self.array().map(u32::from_le_bytes)
    }
}

/// A value with a compact, validated encoding. Implemented here for the message fields, and by
/// the macros for a domain's `Task`, `Command` and `Fact`.
pub trait Codec: Sized {
    /// The most bytes `encode` writes.
    const MAX_SIZE: usize;
    /// Writes the value.
    fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full>;
    /// Reads a value, or `None` if the bytes are not one.
    fn decode(r: &mut Reader<'_>) -> Option<Self>;
}

macro_rules! primitive {
    ($($t:ident),*) => {$(
        impl Codec for $t {
            const MAX_SIZE: usize = core::mem::size_of::<$t>();
            fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full> {
                w.$t(*self)
            }
            fn decode(r: &mut Reader<'_>) -> Option<Self> {
                r.$t()
            }
        }
    )*};
}
primitive!(u8, u16, u32);

impl Codec for CommandId {
    const MAX_SIZE: usize = u16::MAX_SIZE;
    fn encode(&self, w: &mut Writer<'_>) -> Result<(), Full> {
        self.0.encode(w)
    }
    fn decode(r: &mut Reader<'_>) -> Option<Self> {
        u16::decode(r).map(CommandId)
    }
}

/// The larger of two sizes, for sizes composed at compile time.
pub const fn max(a: usize, b: usize) -> usize {
    if a > b {
        a
    } else {
        b
    }
}

/// The largest of `sizes` (0 for none).
pub const fn max_of(sizes: &[usize]) -> usize {
    let mut m = 0;
    let mut k = 0;
    while k < sizes.len() {
        m = max(m, sizes[k]);
        k += 1;
    }
    m
}

/// The bytes of a tag.
pub const TAG_SIZE: usize = 1;

/// Implements [`Codec`] for an enum from one table: each line is a tag byte, the variant, and
/// the variant's fields with their types; the encoding is the tag then the fields, and the size
/// the tag plus the largest variant's fields.
macro_rules! tagged {
    ($ty:ident { $( $tag:literal => $variant:ident $( ( $($f:ident : $ft:ty),* ) )? ),* $(,)? }) => {
        impl $crate::wire::codec::Codec for $ty {
            const MAX_SIZE: usize = $crate::wire::codec::TAG_SIZE
                + $crate::wire::codec::max_of(&[
                    $( 0 $($( + <$ft as $crate::wire::codec::Codec>::MAX_SIZE )*)? ),*
                ]);

            fn encode(
                &self,
                w: &mut $crate::wire::codec::Writer<'_>,
            ) -> Result<(), $crate::wire::codec::Full> {
                w.u8(self.tag())?;
                #[allow(unused_variables)]
                match self {
                    $( $ty::$variant $( ( $($f),* ) )? => {
                        $($( $crate::wire::codec::Codec::encode($f, w)?; )*)?
                    } )*
                }
                Ok(())
            }

            fn decode(r: &mut $crate::wire::codec::Reader<'_>) -> Option<Self> {
                Self::decode_tagged(r.u8()?, r)
            }
        }

        impl $ty {
            /// The value's tag. Out of line: inlined, the compiler wrote the tag in each arm
            /// of the encoder, a test of the writer's room per variant.
            #[inline(never)]
            pub(crate) fn tag(&self) -> u8 {
                match self {
                    $( $ty::$variant { .. } => $tag, )*
                }
            }

            /// Reads the value whose tag, already read, is `tag`: for a codec that reads the
            /// byte itself first (a status byte that is a reason's tag unless it is running's
            /// or done's).
            #[allow(dead_code, unused_variables)]
            pub(crate) fn decode_tagged(
                tag: u8,
                r: &mut $crate::wire::codec::Reader<'_>,
            ) -> Option<Self> {
                Some(match tag {
                    $( $tag => $ty::$variant $( ( $( <$ft as $crate::wire::codec::Codec>::decode(r)? ),* ) )?, )*
                    _ => return None,
                })
            }
        }
    };
}
pub(crate) use tagged;
