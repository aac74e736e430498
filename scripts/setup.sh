#!/usr/bin/env bash
# Installs the system tools `make test` and `make dist` need, on Debian, when
# they are missing: as root through apt-get, otherwise it stops and names the
# packages. Idempotent and quick when everything is there; `.ci/run` and the
# Makefile both call it, so CI and a bare machine get the same set-up.
set -euo pipefail

# command or file that must exist -> Debian package that provides it
need=(
    "libclang.so:libclang-dev"          # fmi-sys' bindgen (cargo test)
    "cc:gcc"                            # the C test host, cc crate
    "g++:g++"                           # libFuzzer's runtime (libfuzzer-sys)
    "valgrind:valgrind"                 # make valgrind
    "x86_64-w64-mingw32-gcc:gcc-mingw-w64-x86-64"   # win64 linker, test host
    "aarch64-linux-gnu-gcc:gcc-aarch64-linux-gnu"   # aarch64 linker, test host
    "/usr/aarch64-linux-gnu/lib/libc.so.6:libc6-dev-arm64-cross"
    "qemu-aarch64:qemu-user"            # runs the aarch64 binaries
    "/usr/lib/wine/wine64:wine64"       # runs the win64 binaries
    "objdump:binutils"                  # glibc symbol and DLL import checks
    "llvm-nm:llvm"                      # export tables of the macOS binaries
    "unzip:unzip"
)

have() {
    case "$1" in
    /*) [ -e "$1" ] ;;
    libclang.so) compgen -G '/usr/lib/llvm-*/lib/libclang.so' >/dev/null ||
        compgen -G '/usr/lib/*/libclang.so' >/dev/null ;;
    *) command -v "$1" >/dev/null 2>&1 ;;
    esac
}

missing=()
for pair in "${need[@]}"; do
    have "${pair%%:*}" || missing+=("${pair##*:}")
done
python3 -m venv --help >/dev/null 2>&1 && python3 -c 'import ensurepip' 2>/dev/null ||
    missing+=(python3-venv)

if [ ${#missing[@]} -gt 0 ]; then
    if [ "$(id -u)" -ne 0 ] || ! command -v apt-get >/dev/null; then
        echo "setup: missing Debian packages: ${missing[*]}" >&2
        echo "setup: install them (apt-get install ${missing[*]}) or run as root" >&2
        exit 1
    fi
    echo "setup: installing ${missing[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# Rust's standard library for the cross targets (rust-toolchain.toml names
# them too; this covers a toolchain not managed by that file).
command -v rustup >/dev/null ||
    { echo "setup: rustup is missing: the cross targets need a rustup toolchain" >&2; exit 1; }
targets=(x86_64-pc-windows-gnu aarch64-unknown-linux-gnu x86_64-apple-darwin aarch64-apple-darwin)
installed=$(rustup target list --installed)
for t in "${targets[@]}"; do
    grep -qx "$t" <<<"$installed" || rustup target add "$t"
done
