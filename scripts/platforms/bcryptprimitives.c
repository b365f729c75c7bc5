/* Test-only stand-in for Windows' bcryptprimitives.dll, which Debian's wine 8 lacks: it exports
 * the one function Rust's std imports from it, ProcessPrng (std's source of hash-map seeds),
 * implemented with RtlGenRandom (advapi32's SystemFunction036), which wine has. Windows 10 and
 * later ship the real DLL; this one is built into target/platforms/ for the wine tests only and
 * never goes into an FMU. */
#include <windows.h>

BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom */

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE; /* the real ProcessPrng always returns TRUE */
}
