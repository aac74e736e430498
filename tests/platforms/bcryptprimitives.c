/* Test-only stand-in for Windows 10's bcryptprimitives.dll, which Wine 8
 * lacks: Rust's standard library imports ProcessPrng from it, so without it
 * the FMU's DLL does not load under Wine. Placed beside the test host, never
 * shipped in an FMU (real Windows has the DLL). */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T size) {
    return BCryptGenRandom(NULL, data, (ULONG)size, BCRYPT_USE_SYSTEM_PREFERRED_RNG) == 0;
}
