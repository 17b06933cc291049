# Sourced by scripts/test: installs Xvfb (a virtual X display) and the X libraries winit
# opens at run time, so the window tests of `shellfold view` run on a machine without a
# display. Elsewhere (no apt) it does nothing: those tests then say Xvfb is missing.
ensure_xvfb() {
    local missing=0
    command -v Xvfb >/dev/null 2>&1 || missing=1
    for lib in libxkbcommon-x11.so.0 libXcursor.so.1 libXrandr.so.2 libXi.so.6 libX11-xcb.so.1; do
        ldconfig -p 2>/dev/null | grep -q "$lib" || missing=1
    done
    if [ "$missing" -eq 0 ] || ! command -v apt-get >/dev/null 2>&1; then
        return 0
    fi
    printf '\n== %s\n' "installing Xvfb and the X libraries of the window (xvfb, libxkbcommon-x11-0, ...)"
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq xvfb libxkbcommon-x11-0 \
        libxcursor1 libxrandr2 libxi6 libx11-xcb1 >/dev/null
}
