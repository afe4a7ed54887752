//! The `registry!` macro: from one list of stages it writes the [`StageId`]
//! enum (the JSON spelling of a scene's `stages` entries), the dispatch from
//! an id to the room that implements [`Stage`], and the [`Scene`] struct
//! (the keys every scene has, then one section per stage that has one).
//!
//! The invocation is in `stages/mod.rs`; a line there is all a new stage
//! adds outside its own folder.
//!
//! [`StageId`]: super::StageId
//! [`Stage`]: super::Stage
//! [`Scene`]: super::Scene

/// See the module docs. Input: the `Scene` struct's own fields, then
/// `stages { <doc> Variant = "json_name" => room::RoomType [, section <doc> field: Type]; … }`.
macro_rules! registry {
    (
        $(#[$scene_meta:meta])*
        pub struct Scene {
            $(
                $(#[$field_meta:meta])*
                pub $field:ident : $field_ty:ty,
            )*
        }
        stages {
            $(
                $(#[$stage_doc:meta])*
                $variant:ident = $json:literal => $room:ident :: $room_ty:ident
                $(, section $(#[$section_doc:meta])* $section:ident : $section_ty:ty)?
                ;
            )*
        }
    ) => {
        /// A stage of a scene. Only the listed stages run.
        #[derive(
            Debug,
            Clone,
            Copy,
            PartialEq,
            Eq,
            Hash,
            PartialOrd,
            Ord,
            serde::Serialize,
            serde::Deserialize,
            schemars::JsonSchema,
        )]
        #[schemars(rename = "Stage")]
        pub enum StageId {
            $(
                $(#[$stage_doc])*
                #[serde(rename = $json)]
                $variant,
            )*
        }

        impl StageId {
            /// Every stage, in run order.
            pub const ALL: &'static [StageId] = &[$(StageId::$variant),*];

            /// Stable name (the JSON spelling).
            pub fn name(self) -> &'static str {
                match self {
                    $(StageId::$variant => $json,)*
                }
            }

            /// The room that runs this stage.
            pub fn stage(self) -> &'static dyn Stage {
                match self {
                    $(StageId::$variant => &$room::$room_ty,)*
                }
            }
        }

        $(#[$scene_meta])*
        pub struct Scene {
            $(
                $(#[$field_meta])*
                pub $field: $field_ty,
            )*
            $($(
                $(#[$section_doc])*
                #[serde(default)]
                pub $section: $section_ty,
            )?)*
        }
    };
}

pub(super) use registry;
