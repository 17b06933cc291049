// Paper (two-sided, diffuse + ambient) and lines (screen-space quads).

struct Uniforms {
    view: mat4x4<f32>,
    proj: mat4x4<f32>,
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
};

@group(0) @binding(0) var<uniform> u: Uniforms;

struct MeshOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) normal: vec3<f32>,
};

@vertex
fn vs_mesh(@location(0) pos: vec3<f32>, @location(1) normal: vec3<f32>) -> MeshOut {
    var o: MeshOut;
    o.clip = u.proj * (u.view * vec4<f32>(pos, 1.0));
    // The view matrix is a rotation plus translation: normals transform with it.
    o.normal = (u.view * vec4<f32>(normal, 0.0)).xyz;
    return o;
}

@fragment
fn fs_mesh(in: MeshOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let len = length(in.normal);
    var n = vec3<f32>(0.0, 0.0, 1.0);
    if len > 1e-12 {
        n = in.normal / len;
    }
    // Triangles are counter-clockwise seen from the front, so a front-facing fragment shows
    // the front; on the back the normal is flipped to face the viewer, lighting both sides.
    var base = u.front.rgb;
    if !front {
        base = u.back.rgb;
        n = -n;
    }
    let shade = u.params.x + u.light.w * max(dot(n, u.light.xyz), 0.0)
        + u.fill.w * max(dot(n, u.fill.xyz), 0.0);
    return vec4<f32>(base * shade, 1.0);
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
