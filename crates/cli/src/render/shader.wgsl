// Paper (two-sided, diffuse + ambient, the key light shadowed, contact darkening), its
// depth seen from the key light (the shadow map), and lines (screen-space quads).

struct Uniforms {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
    // Model coordinates to the key light's shadow-map clip space.
    light_view_proj: mat4x4<f32>,
    front: vec4<f32>,
    back: vec4<f32>,
    // xyz: unit direction towards the key light in view space; w: its strength.
    light: vec4<f32>,
    // The fill light, likewise.
    fill: vec4<f32>,
    // x: ambient; y: line offset towards the eye (world units); z: 1 for perspective.
    params: vec4<f32>,
    // xy: image size in pixels.
    viewport: vec4<f32>,
    // x: 1 to shadow the key light; y: lookup offset along the normal (model units);
    // z: depth bias (light clip depth); w: one shadow-map texel in texture coordinates.
    shadow: vec4<f32>,
};

@group(0) @binding(0) var<uniform> u: Uniforms;
// Not used by the shadow pass, whose layout has the uniforms only.
@group(0) @binding(1) var shadow_map: texture_depth_2d;
@group(0) @binding(2) var shadow_sampler: sampler_comparison;

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
    @location(1) model_pos: vec3<f32>,
    @location(2) model_normal: vec3<f32>,
    @location(3) occlusion: f32,
};

@vertex
fn vs_mesh(
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) occlusion: f32,
) -> MeshOut {
    var o: MeshOut;
    o.clip = u.proj * (u.view * vec4<f32>(pos, 1.0));
    // The view matrix is a rotation plus translation: normals transform with it.
    o.normal = (u.view * vec4<f32>(normal, 0.0)).xyz;
    o.model_pos = pos;
    o.model_normal = normal;
    o.occlusion = occlusion;
    return o;
}

// Depth only: the paper seen from the key light, both sides casting.
@vertex
fn vs_shadow(@location(0) pos: vec3<f32>) -> @builtin(position) vec4<f32> {
    return u.light_view_proj * vec4<f32>(pos, 1.0);
}

// How much of the key light reaches model point `p` on the side whose normal is `n`
// (unit, model coordinates): four comparisons half a texel either way, each filtered over
// 2×2 texels by the sampler, which weighs the 3×3 texels around `p` as a tent (1, 2, 1 in
// each direction): the edge of a shadow is soft and free of steps for four samples.
fn key_light_reaching(p: vec3<f32>, n: vec3<f32>) -> f32 {
    if u.shadow.x < 0.5 {
        return 1.0;
    }
    let q = u.light_view_proj * vec4<f32>(p + n * u.shadow.y, 1.0);
    let uv = vec2<f32>(0.5 + 0.5 * q.x, 0.5 - 0.5 * q.y);
    let depth = q.z - u.shadow.z;
    let h = 0.5 * u.shadow.w;
    let lit = textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2(-h, -h), depth)
        + textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2(h, -h), depth)
        + textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2(-h, h), depth)
        + textureSampleCompareLevel(shadow_map, shadow_sampler, uv + vec2(h, h), depth);
    return 0.25 * lit;
}

@fragment
fn fs_mesh(in: MeshOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let len = length(in.normal);
    var n = vec3<f32>(0.0, 0.0, 1.0);
    var m = vec3<f32>(0.0, 0.0, 1.0);
    if len > 1e-12 {
        n = in.normal / len;
        m = in.model_normal / len;
    }
    // Triangles are counter-clockwise seen from the front, so a front-facing fragment shows
    // the front; on the back the normal is flipped to face the viewer, lighting both sides.
    var base = u.front.rgb;
    if !front {
        base = u.back.rgb;
        n = -n;
        m = -m;
    }
    var key = max(dot(n, u.light.xyz), 0.0);
    if key > 0.0 {
        key *= key_light_reaching(in.model_pos, m);
    }
    let shade = u.params.x + u.light.w * key + u.fill.w * max(dot(n, u.fill.xyz), 0.0);
    return vec4<f32>(base * shade * in.occlusion, 1.0);
}

struct LineIn {
    @location(0) a: vec3<f32>,
    @location(1) b: vec3<f32>,
    @location(2) corner: vec2<f32>,
    @location(3) color: vec4<f32>,
    @location(4) width_cap: vec2<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

// A point moved slightly towards the eye, so lines win the depth test against the paper
// they lie on; along the view ray, so its place in the image does not change.
fn line_clip(p: vec3<f32>) -> vec4<f32> {
    var v = (u.view * vec4<f32>(p, 1.0)).xyz;
    let off = u.params.y;
    if u.params.z > 0.5 {
        let d = length(v);
        if d > 2.0 * off {
            v = v * (1.0 - off / d);
        }
    } else {
        v.z = v.z + off;
    }
    return u.proj * vec4<f32>(v, 1.0);
}

@vertex
fn vs_line(in: LineIn) -> LineOut {
    let ca = line_clip(in.a);
    let cb = line_clip(in.b);
    let half = 0.5 * u.viewport.xy;
    let pa = ca.xy / ca.w * half;
    let pb = cb.xy / cb.w * half;
    var dir = vec2<f32>(1.0, 0.0);
    let len = length(pb - pa);
    if len > 1e-6 {
        dir = (pb - pa) / len;
    }
    let side = vec2<f32>(-dir.y, dir.x);
    let at_b = in.corner.x > 0.5;
    let c = select(ca, cb, at_b);
    let p = select(pa, pb, at_b);
    let along = select(-1.0, 1.0, at_b) * in.width_cap.y;
    let q = p + (side * in.corner.y + dir * along) * (0.5 * in.width_cap.x);
    var o: LineOut;
    o.clip = vec4<f32>(q / half * c.w, c.z, c.w);
    o.color = in.color;
    return o;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    return in.color;
}
