//! The window: winit event loop, wgpu surface, input, and the frame loop
//! (render with the session, blit, present, title).

use super::bench::ReloadBench;
use super::blit::{pick_format, Blitter};
use super::camera::pan_scale;
use super::overlay::{self, FpsCounter, TitleInfo};
use super::reload::{FileEvent, Reload, SceneState, Watcher};
use super::session::Session;
use super::{screenshot, ViewOptions};
use crate::quality::{pixel_samples_for, shading_name};
use crate::scene_builder::Overrides;
use glam::DVec3;
use reyes_pipeline::gpu::exec_choice::ExecChoices;
use reyes_pipeline::{RenderError, Renderer, Shading};
use std::collections::HashSet;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::dpi::{PhysicalPosition, PhysicalSize};
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop, EventLoopProxy};
use winit::keyboard::{KeyCode, ModifiersState, PhysicalKey};
use winit::window::{Window, WindowId};

pub enum UserEvent {
    Files(FileEvent),
}

/// Radians of orbit per pixel of mouse motion.
const ORBIT_PER_PIXEL: f64 = 0.006;
/// Dolly steps per pixel of vertical drag.
const DOLLY_PER_PIXEL: f64 = 0.02;

struct Gpu {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    blitter: Blitter,
    session: Session,
}

struct App {
    args: ViewOptions,
    instance: wgpu::Instance,
    /// Until the window exists.
    state: Option<SceneState>,
    gpu: Option<Gpu>,
    watcher: Option<Watcher>,
    watched: Vec<PathBuf>,
    keys: HashSet<KeyCode>,
    modifiers: ModifiersState,
    buttons: HashSet<MouseButton>,
    cursor: Option<PhysicalPosition<f64>>,
    last_tick: Instant,
    fps: FpsCounter,
    frames: u64,
    last_title: Option<Instant>,
    title: TitleInfo,
    bench: Option<ReloadBench>,
    exit: ExitCode,
}

/// The initial window size: `--size`, else the RIB's resolution scaled
/// down to fit 1600x1000.
fn initial_size(args: &ViewOptions, state: &SceneState) -> [u32; 2] {
    if let Some(s) = args.size {
        return s;
    }
    let r = state
        .loaded()
        .and_then(|l| l.world.camera(&Overrides::default()))
        .map_or([640, 480], |c| c.resolution);
    let scale = (1600.0 / f64::from(r[0]))
        .min(1000.0 / f64::from(r[1]))
        .min(1.0);
    [
        ((f64::from(r[0]) * scale).round() as u32).max(1),
        ((f64::from(r[1]) * scale).round() as u32).max(1),
    ]
}

impl App {
    fn fail(&mut self, event_loop: &ActiveEventLoop, message: &str, code: u8) {
        eprintln!("reyes: {message}");
        self.exit = ExitCode::from(code);
        event_loop.exit();
    }

    fn create_gpu(&mut self, event_loop: &ActiveEventLoop) -> Result<(), (String, u8)> {
        let Some(state) = self.state.take() else {
            return Ok(());
        };
        let [w, h] = initial_size(&self.args, &state);
        let attrs = Window::default_attributes()
            .with_title("reyes view")
            .with_inner_size(PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .map_err(|e| (format!("cannot open a window: {e}"), 1))?,
        );
        let surface = self
            .instance
            .create_surface(window.clone())
            .map_err(|e| (format!("cannot create a surface for the window: {e}"), 1))?;
        let mut renderer = Renderer::for_surface(&self.instance, Some(&surface)).map_err(|e| {
            let code = if matches!(e, RenderError::NoAdapter(_)) {
                2
            } else {
                1
            };
            (e.to_string(), code)
        })?;
        // a viewer renders many frames: `Auto` measures each scene's first
        // (kept for later runs where a choices file is set)
        renderer.set_exec_choices(Some(
            ExecChoices::file_from_env()
                .map_or_else(ExecChoices::in_memory, |f| ExecChoices::with_file(&f)),
        ));
        let caps = surface.get_capabilities(renderer.wgpu_adapter());
        let format = pick_format(&caps.formats)
            .ok_or_else(|| ("the adapter cannot present to this window".to_string(), 1))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(renderer.device(), &config);
        let blitter = Blitter::new(renderer.device(), format);
        let mut session = Session::new(renderer, state);
        session.settings.exec = self.args.exec;
        session.settings.shading = self.args.shading.unwrap_or(Shading::Link);
        session.state.set_resolution([config.width, config.height]);
        eprintln!(
            "reyes view: {} on {} ({:?}); press H for help",
            session.state.path().display(),
            session.renderer.adapter(),
            format
        );
        self.gpu = Some(Gpu {
            window,
            surface,
            config,
            blitter,
            session,
        });
        Ok(())
    }

    fn resize(&mut self, size: PhysicalSize<u32>) {
        let Some(g) = &mut self.gpu else { return };
        if size.width == 0 || size.height == 0 {
            return;
        }
        g.config.width = size.width;
        g.config.height = size.height;
        g.surface.configure(g.session.renderer.device(), &g.config);
        g.session.state.set_resolution([size.width, size.height]);
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, code: KeyCode) {
        let Some(g) = &mut self.gpu else { return };
        let samples = |n| Some(pixel_samples_for(n));
        match code {
            KeyCode::Escape => event_loop.exit(),
            KeyCode::KeyH => eprint!("{}", overlay::HELP),
            KeyCode::KeyR => {
                g.session.state.camera.reset();
                g.session.state.touch();
            }
            KeyCode::KeyM => g.session.toggle_exec(),
            KeyCode::KeyL => {
                g.session.toggle_shading();
                eprintln!(
                    "reyes view: {} mode",
                    shading_name(g.session.settings.shading)
                );
            }
            KeyCode::KeyV => g.session.cycle_aov(),
            KeyCode::Digit1 => g.session.state.set_pixel_samples(samples(1)),
            KeyCode::Digit2 => g.session.state.set_pixel_samples(samples(2)),
            KeyCode::Digit4 => g.session.state.set_pixel_samples(samples(4)),
            KeyCode::Digit8 => g.session.state.set_pixel_samples(samples(8)),
            KeyCode::Digit0 => g
                .session
                .state
                .set_pixel_samples(self.args.samples.map(pixel_samples_for)),
            KeyCode::KeyP => {
                let path = self
                    .args
                    .screenshot
                    .clone()
                    .unwrap_or_else(|| screenshot::next_path(g.session.state.path()));
                match screenshot::save(&mut g.session, &path) {
                    Ok(()) => eprintln!("reyes view: saved {}", path.display()),
                    Err(e) => eprintln!("reyes view: screenshot failed: {e}"),
                }
            }
            _ => {}
        }
    }

    fn mouse_moved(&mut self, to: PhysicalPosition<f64>) {
        let from = self.cursor.replace(to);
        let (Some(g), Some(from)) = (&mut self.gpu, from) else {
            return;
        };
        let (dx, dy) = (to.x - from.x, to.y - from.y);
        if (dx == 0.0 && dy == 0.0) || self.buttons.is_empty() {
            return;
        }
        let left = self.buttons.contains(&MouseButton::Left);
        let pan =
            self.buttons.contains(&MouseButton::Right) || (left && self.modifiers.shift_key());
        let dolly =
            self.buttons.contains(&MouseButton::Middle) || (left && self.modifiers.control_key());
        let state = &mut g.session.state;
        if dolly {
            state.camera.dolly_steps(-dy * DOLLY_PER_PIXEL);
        } else if pan {
            let distance = state.camera.pivot_distance();
            let scale = state
                .loaded()
                .and_then(|l| l.world.camera(state.overrides()))
                .map_or(0.01, |c| {
                    pan_scale(c.projection, c.screen_window, g.config.height, distance)
                });
            // Drag right: the scene follows the mouse, the camera goes left.
            state.camera.pan(-dx * scale, dy * scale);
        } else if left {
            state
                .camera
                .orbit(-dx * ORBIT_PER_PIXEL, dy * ORBIT_PER_PIXEL);
        } else {
            return;
        }
        state.touch();
    }

    /// Flies with the held keys.
    fn fly(&mut self) {
        let now = Instant::now();
        let dt = now.duration_since(self.last_tick).as_secs_f64().min(0.25);
        self.last_tick = now;
        let Some(g) = &mut self.gpu else { return };
        let mut v = DVec3::ZERO;
        for (key, dir) in [
            (KeyCode::KeyW, DVec3::Z),
            (KeyCode::KeyS, -DVec3::Z),
            (KeyCode::KeyD, DVec3::X),
            (KeyCode::KeyA, -DVec3::X),
            (KeyCode::KeyE, DVec3::Y),
            (KeyCode::KeyQ, -DVec3::Y),
        ] {
            if self.keys.contains(&key) {
                v += dir;
            }
        }
        if v == DVec3::ZERO {
            return;
        }
        let boost = if self.modifiers.shift_key() { 4.0 } else { 1.0 };
        let speed = 0.25 * g.session.state.camera.size() * boost;
        g.session.state.camera.fly(v.normalize() * speed * dt);
        g.session.state.touch();
    }

    fn files_changed(&mut self, event: FileEvent) {
        let Some(g) = &mut self.gpu else { return };
        if let Some(b) = &mut self.bench {
            b.on_event(&event);
        }
        let t = Instant::now();
        match g.session.state.on_files_changed(&event.paths) {
            Reload::Rebuilt => {
                let build_ms = t.elapsed().as_secs_f64() * 1e3;
                if let Some(b) = &mut self.bench {
                    b.on_rebuilt(g.session.state.generation(), build_ms);
                } else {
                    eprintln!(
                        "reyes view: reloaded {} ({build_ms:.1} ms)",
                        g.session.state.path().display()
                    );
                }
            }
            Reload::Failed(e) => {
                eprint!("{}", e.text);
                if let Some(b) = &mut self.bench {
                    b.on_failed(&e.text);
                }
            }
            Reload::Ignored => {}
        }
        let watched = g.session.state.watched();
        if watched != self.watched {
            if let Some(w) = &mut self.watcher {
                if let Err(e) = w.set_paths(&watched) {
                    eprintln!("reyes view: {e}");
                }
            }
            self.watched = watched;
        }
    }

    fn redraw(&mut self, event_loop: &ActiveEventLoop) {
        let Some(g) = &mut self.gpu else { return };
        if let Some(s) = self.bench.as_ref().and_then(ReloadBench::shading) {
            g.session.settings.shading = s;
        }
        let start = Instant::now();
        let info = match g.session.frame(false) {
            Ok(f) => f.map(|(info, _)| info),
            Err(e) => {
                eprintln!("reyes view: {e}");
                if matches!(e, RenderError::Device(_)) {
                    self.exit = ExitCode::from(1);
                    event_loop.exit();
                }
                return;
            }
        };
        let present_start = Instant::now();
        let texture = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                g.surface.configure(g.session.renderer.device(), &g.config);
                return;
            }
            _ => return,
        };
        let view = texture
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        let image = g
            .session
            .renderer
            .image_buffer()
            .zip(g.session.resolution());
        g.blitter.draw(
            g.session.renderer.device(),
            g.session.renderer.queue(),
            &view,
            image,
            [g.config.width, g.config.height],
        );
        g.window.pre_present_notify();
        g.session.renderer.queue().present(texture);
        let _ = g
            .session
            .renderer
            .device()
            .poll(wgpu::PollType::wait_indefinitely());
        let now = Instant::now();
        let present_ms = now.duration_since(present_start).as_secs_f64() * 1e3;
        self.fps.frame(now);
        self.frames += 1;
        if let Some(info) = &info {
            if let Some(b) = &mut self.bench {
                b.on_presented(
                    info.generation,
                    info.prepare_ms,
                    info.stats.pipeline_build_ms,
                    info.render_ms,
                    present_ms,
                    now,
                );
            }
            self.title.micropolygons = info.stats.micropolygons;
            self.title.gpu_ms = info.stats.gpu_ms;
            self.title.exec = info.stats.exec.to_string();
        }
        self.title.frame_ms = now.duration_since(start).as_secs_f64() * 1e3;
        self.title.fps = self.fps.fps();
        self.title.resolution = g
            .session
            .resolution()
            .unwrap_or([g.config.width, g.config.height]);
        self.title.pixel_samples = g.session.state.pixel_samples().unwrap_or([1, 1]);
        self.title.shading = shading_name(g.session.settings.shading).into();
        self.title.error = g.session.error().map(|e| e.first_line().to_string());
        if self
            .last_title
            .is_none_or(|t| now.duration_since(t) > Duration::from_millis(250))
        {
            g.window.set_title(&overlay::title(&self.title));
            self.last_title = Some(now);
        }
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            if let Some(path) = &self.args.screenshot {
                match screenshot::save(&mut g.session, path) {
                    Ok(()) => eprintln!("reyes view: saved {}", path.display()),
                    Err(e) => {
                        eprintln!("reyes view: screenshot failed: {e}");
                        self.exit = ExitCode::from(1);
                    }
                }
            }
            event_loop.exit();
        }
        if let Some(b) = &mut self.bench {
            if b.done() {
                let c = g.session.resolution().unwrap_or_default();
                println!(
                    "{}",
                    b.report(
                        &g.session.renderer.adapter(),
                        c,
                        &self.title.exec,
                        self.args.debounce_ms
                    )
                );
                event_loop.exit();
            } else if let Err(e) = b.failure().map_or_else(|| b.tick(), Err) {
                eprintln!("reyes view: bench: {e}");
                self.exit = ExitCode::from(1);
                event_loop.exit();
            }
        }
    }
}

impl ApplicationHandler<UserEvent> for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gpu.is_some() {
            return;
        }
        if let Err((message, code)) = self.create_gpu(event_loop) {
            self.fail(event_loop, &message, code);
        }
    }

    fn user_event(&mut self, _event_loop: &ActiveEventLoop, event: UserEvent) {
        match event {
            UserEvent::Files(e) => self.files_changed(e),
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => self.resize(size),
            WindowEvent::ModifiersChanged(m) => self.modifiers = m.state(),
            WindowEvent::KeyboardInput { event, .. } => {
                let PhysicalKey::Code(code) = event.physical_key else {
                    return;
                };
                match event.state {
                    ElementState::Pressed => {
                        let fresh = self.keys.insert(code);
                        if fresh && !event.repeat {
                            self.key(event_loop, code);
                        }
                    }
                    ElementState::Released => {
                        self.keys.remove(&code);
                    }
                }
            }
            WindowEvent::MouseInput { state, button, .. } => match state {
                ElementState::Pressed => {
                    self.buttons.insert(button);
                }
                ElementState::Released => {
                    self.buttons.remove(&button);
                }
            },
            WindowEvent::CursorMoved { position, .. } => self.mouse_moved(position),
            WindowEvent::CursorLeft { .. } => self.cursor = None,
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => f64::from(y),
                    MouseScrollDelta::PixelDelta(p) => p.y / 40.0,
                };
                if let Some(g) = &mut self.gpu {
                    g.session.state.camera.dolly_steps(steps);
                    g.session.state.touch();
                }
            }
            WindowEvent::Focused(false) => {
                self.keys.clear();
                self.buttons.clear();
            }
            WindowEvent::RedrawRequested => self.redraw(event_loop),
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _event_loop: &ActiveEventLoop) {
        self.fly();
        if let Some(g) = &self.gpu {
            g.window.request_redraw();
        }
    }
}

pub fn run(args: &ViewOptions) -> ExitCode {
    let mut args = args.clone();
    let bench = match args.bench_reload {
        Some(n) => match ReloadBench::new(
            &args.scene,
            n,
            &match args.shading {
                Some(s) => vec![s],
                None => vec![Shading::Link, Shading::Inline],
            },
        ) {
            Ok(b) => {
                args.scene = b.file.clone();
                Some(b)
            }
            Err(e) => {
                eprintln!("reyes: {e}");
                return ExitCode::from(1);
            }
        },
        None => None,
    };
    let overrides = Overrides {
        pixel_samples: args.samples.map(pixel_samples_for),
        ..Overrides::default()
    };
    let state = SceneState::open(&args.scene, overrides);
    if let Some(e) = state.error() {
        eprint!("{}", e.text);
        if bench.is_some() {
            return ExitCode::from(1);
        }
        eprintln!("reyes view: fix the file and save it: the viewer reloads it");
    }
    let mut builder = EventLoop::<UserEvent>::with_user_event();
    // Straight to X11 where there is no Wayland session (winit would try
    // Wayland first and print libwayland's complaints).
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("WAYLAND_DISPLAY").is_none() && std::env::var_os("DISPLAY").is_some() {
        use winit::platform::x11::EventLoopBuilderExtX11;
        builder.with_x11();
    }
    let event_loop = match builder.build() {
        Ok(l) => l,
        Err(e) => {
            eprintln!("reyes: cannot open a window (is DISPLAY or WAYLAND_DISPLAY set?): {e}");
            return ExitCode::from(1);
        }
    };
    event_loop.set_control_flow(ControlFlow::Poll);
    let sink: EventLoopProxy<UserEvent> = event_loop.create_proxy();
    let debounce = Duration::from_millis(args.debounce_ms);
    let watched = state.watched();
    let watcher = match Watcher::new(debounce, move |e| {
        let _ = sink.send_event(UserEvent::Files(e));
    }) {
        Ok(mut w) => {
            if let Err(e) = w.set_paths(&watched) {
                eprintln!("reyes view: hot reload misses some files: {e}");
            }
            Some(w)
        }
        Err(e) => {
            eprintln!("reyes view: hot reload is off: {e}");
            None
        }
    };
    let mut app = App {
        title: TitleInfo {
            file: args
                .scene
                .file_name()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default(),
            exec: "megakernel".into(),
            shading: shading_name(args.shading.unwrap_or(Shading::Link)).into(),
            ..TitleInfo::default()
        },
        args,
        instance: Renderer::instance(),
        state: Some(state),
        gpu: None,
        watcher,
        watched,
        keys: HashSet::new(),
        modifiers: ModifiersState::empty(),
        buttons: HashSet::new(),
        cursor: None,
        last_tick: Instant::now(),
        fps: FpsCounter::default(),
        frames: 0,
        last_title: None,
        bench,
        exit: ExitCode::SUCCESS,
    };
    if let Err(e) = event_loop.run_app(&mut app) {
        eprintln!("reyes view: {e}");
        return ExitCode::from(1);
    }
    // The surface goes before the window it was made from.
    drop(app.gpu.take());
    app.exit
}
