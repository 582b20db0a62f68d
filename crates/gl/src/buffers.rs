//! Buffer objects (GL 2.1 §2.9): `ARRAY_BUFFER` and `ELEMENT_ARRAY_BUFFER`.

use std::collections::HashMap;
use std::sync::Arc;

use crate::Context;
use crate::consts as c;
use crate::data::{GlData, to_bytes};
use crate::error::{GlError, GlResult, fail, invalid_enum, invalid_value};

#[derive(Clone, Debug, Default)]
pub(crate) struct BufferObject {
    /// Shared so a draw can hold it while the application keeps editing (copy on write).
    pub(crate) data: Arc<Vec<u8>>,
    pub(crate) usage: u32,
}

#[derive(Debug, Default)]
pub(crate) struct BufferTable {
    pub(crate) objects: HashMap<u32, BufferObject>,
    next_name: u32,
    pub(crate) array_binding: u32,
    pub(crate) element_binding: u32,
}

/// Largest buffer accepted; bigger requests record OUT_OF_MEMORY instead of aborting.
const MAX_BUFFER_BYTES: usize = 1 << 28;

impl BufferTable {
    pub(crate) fn bytes(&self, name: u32) -> Option<Arc<Vec<u8>>> {
        self.objects.get(&name).map(|b| b.data.clone())
    }
}

impl Context {
    /// `glGenBuffers`: `n` unused names (reserved, the objects exist once bound).
    pub fn gen_buffers(&mut self, n: i32) -> Vec<u32> {
        if let Err(e) = self.not_in_begin("glGenBuffers") {
            self.err.record(e);
            return Vec::new();
        }
        if n < 0 {
            self.err
                .record(invalid_value("glGenBuffers", format!("n = {n}")));
            return Vec::new();
        }
        let t = &mut self.buffers;
        (0..n)
            .map(|_| {
                t.next_name += 1;
                while t.objects.contains_key(&t.next_name) {
                    t.next_name += 1;
                }
                t.objects.insert(t.next_name, BufferObject::default());
                t.next_name
            })
            .collect()
    }

    /// One name, as `glGenBuffers(1, &b)`.
    pub fn gen_buffer(&mut self) -> u32 {
        self.gen_buffers(1).first().copied().unwrap_or(0)
    }

    /// `glIsBuffer`.
    pub fn is_buffer(&self, name: u32) -> bool {
        name != 0 && self.buffers.objects.contains_key(&name)
    }

    fn binding_mut(&mut self, call: &str, target: u32) -> GlResult<&mut u32> {
        match target {
            c::ARRAY_BUFFER => Ok(&mut self.buffers.array_binding),
            c::ELEMENT_ARRAY_BUFFER => Ok(&mut self.buffers.element_binding),
            _ => Err(invalid_enum(call, "target", target)),
        }
    }

    /// `glBindBuffer`: binding a name never generated creates it (GL 2.1 §2.9).
    pub fn bind_buffer(&mut self, target: u32, buffer: u32) {
        let r = self.not_in_begin("glBindBuffer").and_then(|_| {
            *self.binding_mut("glBindBuffer", target)? = buffer;
            if buffer != 0 {
                self.buffers.objects.entry(buffer).or_default();
            }
            Ok(())
        });
        self.check(r);
    }

    /// `glDeleteBuffers`: bindings to deleted buffers (targets and vertex arrays) revert to 0.
    pub fn delete_buffers(&mut self, buffers: &[u32]) {
        if let Err(e) = self.not_in_begin("glDeleteBuffers") {
            return self.err.record(e);
        }
        for &b in buffers {
            if b == 0 || self.buffers.objects.remove(&b).is_none() {
                continue;
            }
            let t = &mut self.buffers;
            if t.array_binding == b {
                t.array_binding = 0;
            }
            if t.element_binding == b {
                t.element_binding = 0;
            }
            self.arrays.forget_buffer(b);
        }
    }

    fn bound_buffer(&mut self, call: &str, target: u32) -> GlResult<&mut BufferObject> {
        let name = *self.binding_mut(call, target)?;
        if name == 0 {
            return Err(fail(
                GlError::InvalidOperation,
                call,
                "no buffer bound to the target",
            ));
        }
        Ok(self.buffers.objects.entry(name).or_default())
    }

    /// `glBufferData`: `size` bytes, copied from `data` (`None` leaves them zero). `data` shorter
    /// than `size` is INVALID_VALUE (GL would read past the end).
    pub fn buffer_data<T: GlData>(
        &mut self,
        target: u32,
        size: isize,
        data: Option<&[T]>,
        usage: u32,
    ) {
        let call = "glBufferData";
        let r = (|| {
            let mut bytes = match data {
                Some(d) => to_bytes(d),
                None => Vec::new(),
            };
            if size < 0 {
                return Err(invalid_value(call, format!("negative size {size}")));
            }
            let size = size as usize;
            if data.is_some() && bytes.len() < size {
                return Err(invalid_value(
                    call,
                    format!("size {size} but data has {} bytes", bytes.len()),
                ));
            }
            if size > MAX_BUFFER_BYTES {
                return Err(fail(GlError::OutOfMemory, call, format!("{size} bytes")));
            }
            if !matches!(
                usage,
                c::STREAM_DRAW
                    | c::STREAM_READ
                    | c::STREAM_COPY
                    | c::STATIC_DRAW
                    | c::STATIC_READ
                    | c::STATIC_COPY
                    | c::DYNAMIC_DRAW
                    | c::DYNAMIC_READ
                    | c::DYNAMIC_COPY
            ) {
                return Err(invalid_enum(call, "usage", usage));
            }
            bytes.resize(size, 0);
            Ok(bytes)
        })();
        let r = r.and_then(|bytes| {
            self.not_in_begin(call)?;
            let b = self.bound_buffer(call, target)?;
            b.data = Arc::new(bytes);
            b.usage = usage;
            Ok(())
        });
        self.check(r);
    }

    /// `glBufferSubData`: INVALID_VALUE if `[offset, offset + size)` leaves the buffer.
    pub fn buffer_sub_data<T: GlData>(
        &mut self,
        target: u32,
        offset: isize,
        size: isize,
        data: &[T],
    ) {
        let call = "glBufferSubData";
        let bytes = to_bytes(data);
        let r = (|| {
            self.not_in_begin(call)?;
            if offset < 0 || size < 0 || bytes.len() < size as usize {
                return Err(invalid_value(
                    call,
                    format!("offset {offset}, size {size}, data {} bytes", bytes.len()),
                ));
            }
            let b = self.bound_buffer(call, target)?;
            let (o, s) = (offset as usize, size as usize);
            if o.checked_add(s).is_none_or(|end| end > b.data.len()) {
                return Err(invalid_value(
                    call,
                    format!("range {o}+{s} past the buffer's {} bytes", b.data.len()),
                ));
            }
            Arc::make_mut(&mut b.data)[o..o + s].copy_from_slice(&bytes[..s]);
            Ok(())
        })();
        self.check(r);
    }

    /// `glGetBufferParameteriv` for `BUFFER_SIZE` and `BUFFER_USAGE`.
    pub fn get_buffer_parameter_i(&mut self, target: u32, pname: u32) -> Option<i64> {
        let call = "glGetBufferParameteriv";
        let r = self.bound_buffer(call, target).and_then(|b| match pname {
            c::BUFFER_SIZE => Ok(b.data.len() as i64),
            c::BUFFER_USAGE => Ok(b.usage as i64),
            _ => Err(invalid_enum(call, "pname", pname)),
        });
        self.check_value(r)
    }
}
