/* Test-only stand-in for Windows' bcryptprimitives.dll, which wine 8 lacks: Rust's
 * standard library imports ProcessPrng from it. Built beside the harness by
 * `cargo xtask test` so that wine can load the FMU's DLL; never shipped. */
#include <windows.h>
#include <ntsecapi.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!RtlGenRandom(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
