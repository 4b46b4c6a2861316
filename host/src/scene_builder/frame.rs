//! The frame: the RISpec's block structure (FrameBegin, WorldBegin,
//! AttributeBegin, TransformBegin and their ends), the options in force,
//! and the camera fixed at `WorldBegin`. Options may only change outside
//! the world block ([`Frame::option_allowed`]).

use super::options::Options;
use super::output::Output;
use super::state::{affine_within_tolerance, GraphicsState};
use super::Overrides;
use crate::diag::{Diagnostic, Location, RiResult};
use glam::DMat4;

/// Where we are in the RISpec's block structure.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Options and the camera transform.
    BeforeWorld,
    /// Inside the (first) world block.
    World,
    /// The first world block has ended; later frames are ignored.
    AfterWorld,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum BlockKind {
    Frame,
    World,
    Attribute,
    Transform,
    /// `SolidBegin`: scopes the graphics state as `AttributeBegin` does
    /// (as Aqsis and the public scenes that rely on it expect).
    Solid,
}

impl BlockKind {
    fn begin(self) -> &'static str {
        match self {
            BlockKind::Frame => "FrameBegin",
            BlockKind::World => "WorldBegin",
            BlockKind::Attribute => "AttributeBegin",
            BlockKind::Transform => "TransformBegin",
            BlockKind::Solid => "SolidBegin",
        }
    }

    fn end(self) -> &'static str {
        match self {
            BlockKind::Frame => "FrameEnd",
            BlockKind::World => "WorldEnd",
            BlockKind::Attribute => "AttributeEnd",
            BlockKind::Transform => "TransformEnd",
            BlockKind::Solid => "SolidEnd",
        }
    }
}

/// An open block and what its end restores.
struct Block {
    kind: BlockKind,
    at: Location,
    /// Restored at the end (`Frame` and `World` and `Attribute`), or only
    /// its `ctm` (`Transform`).
    saved: GraphicsState,
    /// Restored at `FrameEnd`: options are frame-scoped.
    saved_options: Option<Options>,
}

/// The block structure, the options and the camera.
pub(super) struct Frame {
    pub overrides: Overrides,
    pub options: Options,
    stack: Vec<Block>,
    phase: Phase,
    /// Inside a second world block, whose contents are skipped.
    pub ignoring_world: bool,
    /// The skipped world block is a depth pass (a later one may render).
    skipping_depth_pass: bool,
    /// World to camera, fixed at `WorldBegin` (identity before it, so that
    /// `object_to_camera` also works for lights declared before the world).
    pub world_to_camera: DMat4,
    /// The options frozen at the first `WorldBegin`.
    pub frozen: Option<Options>,
    /// Every world block met so far, and the `FrameBegin` number in force.
    pub world_blocks: Vec<super::WorldBlock>,
    frame_number: Option<i32>,
    /// The number of the block rendered.
    pub rendered_frame: Option<i32>,
}

impl Frame {
    pub fn new(overrides: Overrides, options: Options) -> Frame {
        Frame {
            overrides,
            options,
            stack: Vec::new(),
            phase: Phase::BeforeWorld,
            ignoring_world: false,
            skipping_depth_pass: false,
            world_to_camera: DMat4::IDENTITY,
            frozen: None,
            world_blocks: Vec::new(),
            frame_number: None,
            rendered_frame: None,
        }
    }

    pub fn in_world(&self) -> bool {
        self.phase == Phase::World
    }

    /// The current transform of `state`: its space to camera space.
    pub fn current_to_camera(&self, state: &GraphicsState) -> DMat4 {
        self.world_to_camera * state.ctm
    }

    /// Object to camera space; errors where a patch would become rational.
    pub fn object_to_camera(
        &self,
        state: &GraphicsState,
        at: &Location,
        what: &str,
    ) -> RiResult<DMat4> {
        affine_within_tolerance(&self.current_to_camera(state)).ok_or_else(|| {
            Diagnostic::error(
                at,
                format!("the current transformation is projective: {what} needs an affine transformation"),
            )
        })
    }

    /// RISpec: options are frame-wide and may not change inside the world.
    /// Returns `false` (after a warning) where the request is to be ignored.
    pub fn option_allowed(&self, at: &Location, request: &str, out: &mut Output) -> bool {
        if self.in_world() || self.ignoring_world {
            out.warn(
                at,
                format!("`{request}` is an option and cannot change inside WorldBegin/WorldEnd; ignored"),
            );
            return false;
        }
        true
    }

    /// Whether requests that make files (`MakeShadow`) run in this build:
    /// before the world block it builds (the passes before that one have
    /// rendered), and not in `reyes render`'s first scan of the blocks.
    pub fn makes_files(&self) -> bool {
        self.phase == Phase::BeforeWorld && self.overrides.world != Some(usize::MAX)
    }

    /// The errors only visible at end of file: open blocks, no world.
    pub fn check_end(&self, eof: &Location) -> RiResult {
        if let Some(open) = self.stack.last() {
            return Err(Diagnostic::error(
                &open.at,
                format!(
                    "`{}` is not closed before the end of the file",
                    open.kind.begin()
                ),
            ));
        }
        if self.world_blocks.is_empty() {
            return Err(Diagnostic::error(
                eof,
                "the file has no WorldBegin/WorldEnd block: nothing to render",
            ));
        }
        if self.frozen.is_none() && self.overrides.world.is_none() {
            return Err(Diagnostic::error(
                eof,
                "the file's world blocks are all depth passes: nothing to render",
            ));
        }
        Ok(())
    }

    fn open(&mut self, at: &Location, kind: BlockKind, state: &GraphicsState) {
        let saved_options = (kind == BlockKind::Frame).then(|| self.options.clone());
        self.stack.push(Block {
            kind,
            at: at.clone(),
            saved: state.clone(),
            saved_options,
        });
    }

    /// Pops the innermost block, which must be of `kind`.
    fn close(&mut self, at: &Location, kind: BlockKind) -> RiResult<Block> {
        let open = self.stack.iter().any(|b| b.kind == kind);
        match self.stack.last() {
            Some(top) if top.kind == kind => Ok(self.stack.pop().expect("checked")),
            Some(top) if open => Err(Diagnostic::error(
                at,
                format!(
                    "`{}` does not match the open `{}` at {}:{}",
                    kind.end(),
                    top.kind.begin(),
                    top.at.line,
                    top.at.col
                ),
            )),
            _ => Err(Diagnostic::error(
                at,
                format!("`{}` without a matching `{}`", kind.end(), kind.begin()),
            )),
        }
    }

    pub fn frame_begin(&mut self, at: &Location, state: &GraphicsState, number: i32) -> RiResult {
        self.frame_number = Some(number);
        if let Some(b) = self
            .stack
            .iter()
            .find(|b| matches!(b.kind, BlockKind::Frame | BlockKind::World))
        {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`FrameBegin` inside the `{}` at {}:{}",
                    b.kind.begin(),
                    b.at.line,
                    b.at.col
                ),
            ));
        }
        self.open(at, BlockKind::Frame, state);
        Ok(())
    }

    pub fn frame_end(&mut self, at: &Location, state: &mut GraphicsState) -> RiResult {
        let block = self.close(at, BlockKind::Frame)?;
        *state = block.saved;
        if let Some(options) = block.saved_options {
            self.options = options;
        }
        self.frame_number = None;
        Ok(())
    }

    pub fn world_begin(
        &mut self,
        at: &Location,
        state: &mut GraphicsState,
        out: &mut Output,
    ) -> RiResult {
        if let Some(b) = self.stack.iter().find(|b| b.kind != BlockKind::Frame) {
            return Err(Diagnostic::error(
                at,
                format!(
                    "`WorldBegin` inside the `{}` at {}:{}",
                    b.kind.begin(),
                    b.at.line,
                    b.at.col
                ),
            ));
        }
        self.open(at, BlockKind::World, state);
        let index = self.world_blocks.len();
        let depth_pass = self
            .options
            .display
            .as_ref()
            .is_some_and(|d| d.is_depth_only());
        self.world_blocks.push(super::WorldBlock {
            frame: self.frame_number,
            depth_pass,
        });
        if let Some(k) = self.overrides.world {
            // one chosen block renders; the others are skipped silently
            if index != k {
                self.ignoring_world = true;
                // before the chosen one, the phase stays (it is to come)
                self.skipping_depth_pass = index < k;
                state.ctm = DMat4::IDENTITY;
                return Ok(());
            }
        } else if self.phase == Phase::BeforeWorld {
            if let Some(d) = self.options.display.as_ref().filter(|d| d.is_depth_only()) {
                // A shadow or depth pass where one world block is built
                // (`reyes view`): skip it and let a later world block (the
                // beauty pass) be the one, with the maps on disk.
                let message = format!(
                    "display {:?} (type {:?}, mode {:?}) is a depth pass: this build shows one world block, so it is skipped and the beauty pass reads the maps already on disk (`reyes render` renders every pass in order)",
                    d.name, d.kind, d.mode
                );
                out.warn(at, message);
                self.ignoring_world = true;
                self.skipping_depth_pass = true;
                state.ctm = DMat4::IDENTITY;
                return Ok(());
            }
        }
        if self.phase == Phase::AfterWorld {
            self.ignoring_world = true;
            out.warn_once(
                "second world".into(),
                at,
                "only the first world block is rendered; later ones are ignored".into(),
            );
            state.ctm = DMat4::IDENTITY;
            return Ok(());
        }
        self.phase = Phase::World;
        self.rendered_frame = self.frame_number;
        self.world_to_camera = state.ctm;
        out.scene.spaces.world_to_camera = super::matrix_f32(&self.world_to_camera);
        state.ctm = DMat4::IDENTITY;
        out.scene.camera = self.options.camera(&self.overrides);
        out.scene.option_lookups = super::attribute_lookups::options(&self.options.user);
        out.scene.texture_memory = self
            .overrides
            .texture_memory
            .or(self.options.texture_memory);
        self.frozen = Some(self.options.clone());
        Ok(())
    }

    pub fn world_end(&mut self, at: &Location, state: &mut GraphicsState) -> RiResult {
        let block = self.close(at, BlockKind::World)?;
        *state = block.saved;
        self.ignoring_world = false;
        if !std::mem::take(&mut self.skipping_depth_pass) {
            self.phase = Phase::AfterWorld;
        }
        Ok(())
    }

    pub fn attribute_begin(&mut self, at: &Location, state: &GraphicsState) -> RiResult {
        self.open(at, BlockKind::Attribute, state);
        Ok(())
    }

    pub fn attribute_end(&mut self, at: &Location, state: &mut GraphicsState) -> RiResult {
        let block = self.close(at, BlockKind::Attribute)?;
        *state = block.saved;
        Ok(())
    }

    pub fn solid_begin(&mut self, at: &Location, state: &GraphicsState) {
        self.open(at, BlockKind::Solid, state);
    }

    pub fn solid_end(&mut self, at: &Location, state: &mut GraphicsState) -> RiResult {
        let block = self.close(at, BlockKind::Solid)?;
        *state = block.saved;
        Ok(())
    }

    pub fn transform_begin(&mut self, at: &Location, state: &GraphicsState) -> RiResult {
        self.open(at, BlockKind::Transform, state);
        Ok(())
    }

    pub fn transform_end(&mut self, at: &Location, state: &mut GraphicsState) -> RiResult {
        let block = self.close(at, BlockKind::Transform)?;
        state.ctm = block.saved.ctm;
        Ok(())
    }
}
