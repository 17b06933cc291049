# Sourced by scripts/fold and scripts/test: installs Debian's software Vulkan driver
# (lavapipe) where no Vulkan driver is installed, so headless wgpu finds an adapter on a
# machine without a GPU. Elsewhere (another distribution, no apt) it does nothing: the
# renderer then says what is missing.
ensure_vulkan() {
    if ls /usr/share/vulkan/icd.d/*.json >/dev/null 2>&1; then
        return 0
    fi
    if ! command -v apt-get >/dev/null 2>&1; then
        return 0
    fi
    printf '\n== %s\n' "installing the software Vulkan driver (mesa-vulkan-drivers, libvulkan1)"
    local sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq mesa-vulkan-drivers libvulkan1 >/dev/null
}
