//! Protobuf descriptors of the recorded messages, built in code (no protoc at build time) to
//! match `messages.rs` and `proto/`. Each MCAP schema carries a FileDescriptorSet.

use prost::Message as _;
use prost_types::field_descriptor_proto::{Label, Type};
use prost_types::{
    DescriptorProto, EnumDescriptorProto, EnumValueDescriptorProto, FieldDescriptorProto,
    FileDescriptorProto, FileDescriptorSet,
};

/// (name, number, type, repeated, message/enum type name)
type F = (&'static str, i32, Type, bool, &'static str);

fn field(f: &F) -> FieldDescriptorProto {
    let (name, number, ty, repeated, type_name) = *f;
    let packed = repeated && !matches!(ty, Type::Message | Type::String | Type::Bytes);
    FieldDescriptorProto {
        name: Some(name.into()),
        number: Some(number),
        label: Some(if repeated {
            Label::Repeated
        } else {
            Label::Optional
        } as i32),
        r#type: Some(ty as i32),
        type_name: (!type_name.is_empty()).then(|| type_name.to_string()),
        json_name: Some(name.into()),
        options: packed.then(|| prost_types::FieldOptions {
            packed: Some(true),
            ..Default::default()
        }),
        ..Default::default()
    }
}

fn message(name: &str, fields: &[F]) -> DescriptorProto {
    DescriptorProto {
        name: Some(name.into()),
        field: fields.iter().map(field).collect(),
        ..Default::default()
    }
}

fn file(name: &str, package: &str, messages: Vec<DescriptorProto>) -> FileDescriptorProto {
    FileDescriptorProto {
        name: Some(name.into()),
        package: Some(package.into()),
        message_type: messages,
        syntax: Some("proto3".into()),
        ..Default::default()
    }
}

fn foxglove_file() -> FileDescriptorProto {
    use Type::*;
    let xyz: [F; 3] = [
        ("x", 1, Double, false, ""),
        ("y", 2, Double, false, ""),
        ("z", 3, Double, false, ""),
    ];
    let mut line = message(
        "LinePrimitive",
        &[
            ("type", 1, Enum, false, ".foxglove.LinePrimitive.Type"),
            ("pose", 2, Message, false, ".foxglove.Pose"),
            ("thickness", 3, Double, false, ""),
            ("scale_invariant", 4, Bool, false, ""),
            ("points", 5, Message, true, ".foxglove.Point3"),
            ("color", 6, Message, false, ".foxglove.Color"),
            ("colors", 7, Message, true, ".foxglove.Color"),
            ("indices", 8, Fixed32, true, ""),
        ],
    );
    line.enum_type.push(EnumDescriptorProto {
        name: Some("Type".into()),
        value: ["LINE_STRIP", "LINE_LOOP", "LINE_LIST"]
            .iter()
            .enumerate()
            .map(|(i, n)| EnumValueDescriptorProto {
                name: Some((*n).into()),
                number: Some(i as i32),
                ..Default::default()
            })
            .collect(),
        ..Default::default()
    });
    file(
        "foxglove/scene.proto",
        "foxglove",
        vec![
            message("Vector3", &xyz),
            message("Point3", &xyz),
            message(
                "Quaternion",
                &[xyz[0], xyz[1], xyz[2], ("w", 4, Double, false, "")],
            ),
            message(
                "Pose",
                &[
                    ("position", 1, Message, false, ".foxglove.Vector3"),
                    ("orientation", 2, Message, false, ".foxglove.Quaternion"),
                ],
            ),
            message(
                "Color",
                &[
                    ("r", 1, Double, false, ""),
                    ("g", 2, Double, false, ""),
                    ("b", 3, Double, false, ""),
                    ("a", 4, Double, false, ""),
                ],
            ),
            message(
                "TriangleListPrimitive",
                &[
                    ("pose", 1, Message, false, ".foxglove.Pose"),
                    ("points", 2, Message, true, ".foxglove.Point3"),
                    ("color", 3, Message, false, ".foxglove.Color"),
                    ("colors", 4, Message, true, ".foxglove.Color"),
                    ("indices", 5, Fixed32, true, ""),
                ],
            ),
            line,
            message(
                "SceneEntity",
                &[
                    ("frame_id", 2, String, false, ""),
                    ("id", 3, String, false, ""),
                    ("frame_locked", 5, Bool, false, ""),
                    ("lines", 11, Message, true, ".foxglove.LinePrimitive"),
                    (
                        "triangles",
                        12,
                        Message,
                        true,
                        ".foxglove.TriangleListPrimitive",
                    ),
                ],
            ),
            message(
                "SceneUpdate",
                &[("entities", 2, Message, true, ".foxglove.SceneEntity")],
            ),
        ],
    )
}

fn shellfold_file() -> FileDescriptorProto {
    use Type::*;
    file(
        "shellfold.proto",
        "shellfold",
        vec![
            message(
                "State",
                &[
                    ("frame", 1, Uint64, false, ""),
                    ("time", 2, Double, false, ""),
                    ("topology_version", 3, Uint64, false, ""),
                    ("positions", 4, Double, true, ""),
                ],
            ),
            message(
                "Topology",
                &[
                    ("topology_version", 1, Uint64, false, ""),
                    ("triangles", 2, Uint32, true, ""),
                    ("edges", 3, Uint32, true, ""),
                    ("edge_kinds", 4, String, false, ""),
                    ("material_coords", 5, Double, true, ""),
                    ("first_new_vertex", 6, Uint32, false, ""),
                ],
            ),
            message(
                "Edges",
                &[
                    ("time", 1, Double, false, ""),
                    ("edge", 2, Uint32, true, ""),
                    ("rest_angle", 3, Double, true, ""),
                    ("angle", 4, Double, true, ""),
                ],
            ),
            message(
                "Diagnostics",
                &[
                    ("time", 1, Double, false, ""),
                    ("dt", 2, Double, false, ""),
                    ("min_substep", 3, Double, false, ""),
                    ("substeps", 4, Uint32, false, ""),
                    ("rejected", 5, Uint32, false, ""),
                    ("newton_iterations", 6, Uint32, false, ""),
                    ("line_search_steps", 7, Uint32, false, ""),
                    ("cg_iterations", 8, Uint32, false, ""),
                    ("factorizations", 9, Uint32, false, ""),
                    ("residual", 10, Double, false, ""),
                    ("stretch", 11, Double, false, ""),
                    ("bend", 12, Double, false, ""),
                    ("crease", 13, Double, false, ""),
                    ("gravity", 14, Double, false, ""),
                    ("kinetic", 15, Double, false, ""),
                    ("total", 16, Double, false, ""),
                    ("contact_pairs", 17, Uint32, false, ""),
                    ("contact_min_gap", 18, Double, false, ""),
                    ("contact_energy", 19, Double, false, ""),
                    ("contact_caps", 20, Uint32, false, ""),
                ],
            ),
        ],
    )
}

/// The serialized FileDescriptorSet for `foxglove.*` (true) or `shellfold.*` (false) types.
pub fn descriptor_set(foxglove: bool) -> Vec<u8> {
    let f = if foxglove {
        foxglove_file()
    } else {
        shellfold_file()
    };
    FileDescriptorSet { file: vec![f] }.encode_to_vec()
}
