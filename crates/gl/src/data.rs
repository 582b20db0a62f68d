//! Typed client data at the API edge: the element types GL reads from memory
//! (GL 2.1 table 2.5) and where a vertex array's data comes from.

/// A GL component type (`GL_FLOAT`, `GL_UNSIGNED_BYTE`, …).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum ScalarType {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl ScalarType {
    pub(crate) fn from_gl(e: u32) -> Option<ScalarType> {
        use crate::consts as c;
        Some(match e {
            c::BYTE => ScalarType::I8,
            c::UNSIGNED_BYTE => ScalarType::U8,
            c::SHORT => ScalarType::I16,
            c::UNSIGNED_SHORT => ScalarType::U16,
            c::INT => ScalarType::I32,
            c::UNSIGNED_INT => ScalarType::U32,
            c::FLOAT => ScalarType::F32,
            c::DOUBLE => ScalarType::F64,
            _ => return None,
        })
    }

    pub(crate) fn size(self) -> usize {
        match self {
            ScalarType::I8 | ScalarType::U8 => 1,
            ScalarType::I16 | ScalarType::U16 => 2,
            ScalarType::I32 | ScalarType::U32 | ScalarType::F32 => 4,
            ScalarType::F64 => 8,
        }
    }

    /// Reads one component at the start of `b` (at least `size()` bytes, native endianness as
    /// a C program's memory would be), converting as GL 2.1 table 2.9 says: normalized signed
    /// values map `c` to `(2c + 1) / (2^b − 1)`, unsigned ones to `c / (2^b − 1)`.
    pub(crate) fn read(self, b: &[u8], normalized: bool) -> f32 {
        fn arr<const N: usize>(b: &[u8]) -> [u8; N] {
            let mut a = [0u8; N];
            a.copy_from_slice(&b[..N]);
            a
        }
        match self {
            ScalarType::F32 => f32::from_ne_bytes(arr(b)),
            ScalarType::F64 => f64::from_ne_bytes(arr(b)) as f32,
            ScalarType::U8 => norm_u(b[0] as f64, 255.0, normalized),
            ScalarType::U16 => norm_u(u16::from_ne_bytes(arr(b)) as f64, 65535.0, normalized),
            ScalarType::U32 => norm_u(u32::from_ne_bytes(arr(b)) as f64, 4294967295.0, normalized),
            ScalarType::I8 => norm_s(b[0] as i8 as f64, 255.0, normalized),
            ScalarType::I16 => norm_s(i16::from_ne_bytes(arr(b)) as f64, 65535.0, normalized),
            ScalarType::I32 => norm_s(i32::from_ne_bytes(arr(b)) as f64, 4294967295.0, normalized),
        }
    }
}

fn norm_u(c: f64, max: f64, normalized: bool) -> f32 {
    if normalized {
        (c / max) as f32
    } else {
        c as f32
    }
}

fn norm_s(c: f64, max: f64, normalized: bool) -> f32 {
    if normalized {
        ((2.0 * c + 1.0) / max) as f32
    } else {
        c as f32
    }
}

/// Element types an application may hand to `buffer_data`, `tex_image_*`, client arrays.
/// Values are copied as the bytes a C program would have in memory.
pub trait GlData: Copy {
    /// The GL type enumerant of this element type.
    const GL_TYPE: u32;
    /// Appends the native-endian bytes of `data` to `out`.
    fn extend_bytes(data: &[Self], out: &mut Vec<u8>);
}

macro_rules! gl_data {
    ($($t:ty => $e:ident),*) => {$(
        impl GlData for $t {
            const GL_TYPE: u32 = crate::consts::$e;
            fn extend_bytes(data: &[Self], out: &mut Vec<u8>) {
                out.reserve(std::mem::size_of_val(data));
                for v in data {
                    out.extend_from_slice(&v.to_ne_bytes());
                }
            }
        }
    )*};
}
gl_data!(u8 => UNSIGNED_BYTE, i8 => BYTE, u16 => UNSIGNED_SHORT, i16 => SHORT,
    u32 => UNSIGNED_INT, i32 => INT, f32 => FLOAT, f64 => DOUBLE);

pub(crate) fn to_bytes<T: GlData>(data: &[T]) -> Vec<u8> {
    let mut v = Vec::new();
    T::extend_bytes(data, &mut v);
    v
}

/// Where a vertex array (or a `draw_elements` index list) reads its data: GL's `pointer`
/// argument. An integer is a byte offset into the buffer bound at the call (`ARRAY_BUFFER` for
/// arrays, `ELEMENT_ARRAY_BUFFER` for indices), as in GL when a buffer is bound; a slice is
/// client memory, **copied at the call** (GL would read it at draw time — in Rust the borrow
/// cannot outlive the call).
#[derive(Clone, Debug, PartialEq)]
pub enum ArraySource {
    /// Byte offset into the bound buffer object. Negative offsets are invalid.
    Offset(i64),
    /// Client data, as bytes.
    Client(std::sync::Arc<[u8]>),
}

impl From<usize> for ArraySource {
    fn from(v: usize) -> Self {
        ArraySource::Offset(v as i64)
    }
}
impl From<i32> for ArraySource {
    fn from(v: i32) -> Self {
        ArraySource::Offset(v as i64)
    }
}
impl From<u32> for ArraySource {
    fn from(v: u32) -> Self {
        ArraySource::Offset(v as i64)
    }
}
impl<T: GlData> From<&[T]> for ArraySource {
    fn from(v: &[T]) -> Self {
        ArraySource::Client(to_bytes(v).into())
    }
}
impl<T: GlData, const N: usize> From<&[T; N]> for ArraySource {
    fn from(v: &[T; N]) -> Self {
        ArraySource::Client(to_bytes(v.as_slice()).into())
    }
}
impl<T: GlData> From<&Vec<T>> for ArraySource {
    fn from(v: &Vec<T>) -> Self {
        ArraySource::Client(to_bytes(v.as_slice()).into())
    }
}
