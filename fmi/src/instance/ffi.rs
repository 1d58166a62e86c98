//! The C side of an instance: the instance behind a pointer (with the allowed-state
//! check and the panic guard), the FMU states behind pointers, the log categories from
//! C strings, and C arrays and strings.

use std::ffi::{c_char, c_void};
use std::panic::{catch_unwind, AssertUnwindSafe};

use super::{Instance, Snapshot, State, Status};
use crate::Model;

impl<M: Model> Instance<M> {
    /// `fmiXSetDebugLogging` from its C arguments.
    ///
    /// # Safety
    /// `categories` must point to `n` null or NUL-terminated strings when `n > 0`.
    pub unsafe fn set_debug_logging(
        &mut self,
        function: &str,
        on: bool,
        categories: *const *const c_char,
        n: usize,
    ) -> Status {
        let Some(pointers) = (unsafe { slice(categories, n) }) else {
            self.error(&format!("{function}: categories is null"));
            return Status::Error;
        };
        let names: Vec<String> = pointers
            .iter()
            .map(|&p| unsafe { string(p) }.unwrap_or_default())
            .collect();
        match self.logger.set_debug_logging(on, &names) {
            Ok(()) => Status::Ok,
            Err(e) => {
                self.error(&format!("{function}: {e}"));
                Status::Error
            }
        }
    }

    // The FMU state functions of both standards, from their C arguments. `term` is
    // the standard's spelling in messages ("FMUstate" in FMI 2, "FMUState" in FMI 3);
    // a state pointer is a `Box<Snapshot>` made here and freed by `free_fmu_state`.

    /// `fmiXGetFMUstate`: a copy of the state into `*slot` (reusing the copy there
    /// when it is one already).
    ///
    /// # Safety
    /// `slot` must be null or valid, and `*slot` null or a state from this library.
    pub unsafe fn get_fmu_state(&self, function: &str, term: &str, slot: *mut *mut c_void) -> Status {
        let Some(slot) = (unsafe { slot.as_mut() }) else {
            self.error(&format!("{function}: {term} is null"));
            return Status::Error;
        };
        let snapshot = self.snapshot();
        if slot.is_null() {
            *slot = Box::into_raw(Box::new(snapshot)) as *mut c_void;
        } else {
            // SAFETY: the caller guarantees a state from this library.
            unsafe { *(*slot as *mut Snapshot<M>) = snapshot };
        }
        Status::Ok
    }

    /// `fmiXSetFMUstate`: restores the state behind `state`.
    ///
    /// # Safety
    /// `state` must be null or a state from this library.
    pub unsafe fn set_fmu_state(&mut self, function: &str, term: &str, state: *mut c_void) -> Status {
        match unsafe { (state as *const Snapshot<M>).as_ref() } {
            Some(snapshot) => self.restore(function, snapshot),
            None => {
                self.error(&format!("{function}: {term} is null"));
                Status::Error
            }
        }
    }

    /// `fmiXFreeFMUstate`: frees `*slot` (if any) and nulls it.
    ///
    /// # Safety
    /// `slot` must be null or valid, and `*slot` null or a state from this library
    /// not yet freed.
    pub unsafe fn free_fmu_state(slot: *mut *mut c_void) -> Status {
        if let Some(slot) = unsafe { slot.as_mut() } {
            if !slot.is_null() {
                drop(unsafe { Box::from_raw(*slot as *mut Snapshot<M>) });
                *slot = std::ptr::null_mut();
            }
        }
        Status::Ok
    }

    /// `fmiXSerializedFMUstateSize`: every state has the same size.
    ///
    /// # Safety
    /// `size` must be null or valid.
    pub unsafe fn serialized_fmu_state_size(&self, function: &str, size: *mut usize) -> Status {
        match unsafe { size.as_mut() } {
            Some(size) => {
                *size = Snapshot::<M>::serialized_size();
                Status::Ok
            }
            None => {
                self.error(&format!("{function}: size is null"));
                Status::Error
            }
        }
    }

    /// `fmiXSerializeFMUstate`: the versioned byte form of [`Snapshot`] into the
    /// `size` bytes at `bytes`, which must be exactly its size.
    ///
    /// # Safety
    /// `state` must be null or a state from this library; `bytes` null or `size`
    /// writable bytes.
    pub unsafe fn serialize_fmu_state(
        &self,
        function: &str,
        term: &str,
        state: *mut c_void,
        bytes: *mut u8,
        size: usize,
    ) -> Status {
        let (Some(snapshot), Some(out)) = (unsafe { (state as *const Snapshot<M>).as_ref() }, unsafe {
            slice_mut(bytes, size)
        }) else {
            self.error(&format!("{function}: {term} or serializedState is null"));
            return Status::Error;
        };
        let data = snapshot.serialize();
        if data.len() != size {
            self.error(&format!("{function}: size is {size}, must be {}", data.len()));
            return Status::Error;
        }
        out.copy_from_slice(&data);
        Status::Ok
    }

    /// `fmiXDeSerializeFMUstate`: a new state in `*slot` from the `size` bytes at
    /// `bytes`.
    ///
    /// # Safety
    /// `bytes` must be null or `size` readable bytes; `slot` null or valid.
    pub unsafe fn deserialize_fmu_state(
        &self,
        function: &str,
        term: &str,
        bytes: *const u8,
        size: usize,
        slot: *mut *mut c_void,
    ) -> Status {
        let (Some(data), Some(slot)) = (unsafe { slice(bytes, size) }, unsafe { slot.as_mut() }) else {
            self.error(&format!("{function}: serializedState or {term} is null"));
            return Status::Error;
        };
        match Snapshot::<M>::deserialize(data) {
            Ok(snapshot) => {
                *slot = Box::into_raw(Box::new(snapshot)) as *mut c_void;
                Status::Ok
            }
            Err(e) => {
                self.error(&format!("{function}: {e}"));
                Status::Error
            }
        }
    }
}

/// Runs `body` on the instance behind `pointer` if the current state is in
/// `allowed`: logs and returns Error otherwise. A panic in `body` is caught, logged
/// and turned into Fatal; it never unwinds into the importer. Error and Fatal results
/// move the instance into the matching state, as the standards say.
///
/// # Safety
/// `pointer` must be null or an instance returned by this library and not yet freed,
/// used by one thread at a time.
pub unsafe fn call<M: Model>(
    pointer: *mut c_void,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Status {
    if pointer.is_null() {
        return Status::Error;
    }
    // SAFETY: the caller guarantees a live instance used by one thread.
    let instance = unsafe { &mut *(pointer as *mut Instance<M>) };
    if instance.logger.calls_enabled() {
        instance.logger.log(Status::Ok, "logCalls", function);
    }
    if instance.state.bit() & allowed == 0 {
        let message = format!(
            "{function}: illegal call sequence (not allowed in state {:?})",
            instance.state
        );
        instance.error(&message);
        if instance.state != State::Fatal {
            instance.state = State::Error;
        }
        return Status::Error;
    }
    let result = catch_unwind(AssertUnwindSafe(|| body(&mut *instance)));
    match result {
        Ok(status) => {
            match status {
                Status::Error => instance.state = State::Error,
                Status::Fatal => instance.state = State::Fatal,
                _ => {}
            }
            status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            instance.state = State::Fatal;
            instance.logger.log(
                Status::Fatal,
                "logStatusFatal",
                &format!("{function}: internal error: {what}"),
            );
            Status::Fatal
        }
    }
}

/// Runs `body` catching panics, for functions without an instance (instantiate).
pub fn guarded<T>(fallback: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or(fallback)
}

/// Reads a C array; null with `n = 0` is an empty slice.
///
/// # Safety
/// `pointer` must point to `n` valid elements when `n > 0`.
pub unsafe fn slice<'a, T>(pointer: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees n valid elements.
        Some(unsafe { std::slice::from_raw_parts(pointer, n) })
    }
}

/// A writable C array; null with `n = 0` is an empty slice.
///
/// # Safety
/// `pointer` must point to `n` valid, writable elements when `n > 0`.
pub unsafe fn slice_mut<'a, T>(pointer: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees n valid elements.
        Some(unsafe { std::slice::from_raw_parts_mut(pointer, n) })
    }
}

/// Reads a C string (lossy), `None` for null.
///
/// # Safety
/// `pointer` must be null or a NUL-terminated string.
pub unsafe fn string(pointer: *const c_char) -> Option<String> {
    if pointer.is_null() {
        None
    } else {
        // SAFETY: the caller guarantees a NUL-terminated string.
        Some(
            unsafe { std::ffi::CStr::from_ptr(pointer) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}
