//! Viewer scripts (`relieflab show --script FILE`): the workspace driven from a file, one
//! command per line, so that CI and teachers can replay a session — move a slider, switch a
//! debug view, split, wait for a hot reload — and keep screenshots of it. Each command is
//! echoed to stdout as `script: <line>` once it is done, so a program that drives the
//! viewer (the window test edits a shader on disk) knows where it stands.
//!
//! ```text
//! # comments and blank lines are skipped
//! frames 3                  # draw three frames
//! set depth_scale=0.1       # as if the slider moved (A); set-b, set-c, set-d for the others
//! debug steps               # color, hit, steps, normal, shadow
//! split relief              # B = relief; `split off` closes it; `difference on|off` (A vs B)
//! split relief pom cone     # B, C, D: four panels in a 2 × 2 grid
//! technique pom | material bricks | model sphere | view grazing
//! screenshot out/a.png      # the 3D view after the next frame; window-screenshot: all
//! wait error 30             # until the error pane shows an error (at most 30 s)
//! wait reload 30            # until a reload succeeds after the previous command finished
//! time 2.5                  # stop the clock at 2.5 s (animated techniques)
//! print values              # "values: name=value ..." of A
//! inspect 120,80            # the ray inspector on, at that pixel of each panel; `inspect off`
//! print inspection          # "inspection: <technique> at pixel ...: N fetches ..." per panel
//! ```
//! The window closes after the last command.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use anyhow::{anyhow, bail, Result};

use super::technique_dir;
use crate::files::{Format, Output};
use crate::render::{OutputMode, View};

/// What a `wait` waits for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitFor {
    /// The effect (A or B) reports an error.
    Error,
    /// A reload of A succeeded after the previous command finished.
    Reload,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    Frames(u32),
    /// `name=value` for panel 0 (A), 1 (B), 2 (C) or 3 (D), checked against the effect
    /// when it runs.
    Set {
        panel: usize,
        assignment: String,
    },
    Technique(String),
    /// The other panels' techniques, B first (none: the side-by-side view off).
    Split(Vec<String>),
    Material(String),
    Model(String),
    View(View),
    Debug(OutputMode),
    Difference(bool),
    Screenshot(PathBuf),
    WindowScreenshot(PathBuf),
    Wait {
        until: WaitFor,
        timeout: Duration,
    },
    /// Stop the clock at this many seconds (animated techniques, deterministic pictures).
    Time(f32),
    PrintValues,
    /// The inspector on at a pixel of the panels, or off.
    Inspect(Option<(u32, u32)>),
    PrintInspection,
}

/// One line of a script.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// `file:line`, for messages.
    pub at: String,
    /// The line as written, echoed when done.
    pub text: String,
    pub command: Command,
}

/// Reads a script; an unknown command or a bad argument names the file and line.
pub fn load(path: &Path) -> Result<Vec<Step>> {
    let text = crate::files::read_text(path).map_err(|e| anyhow!("{}: the script {e}", path.display()))?;
    parse(&path.display().to_string(), &text)
}

pub fn parse(name: &str, text: &str) -> Result<Vec<Step>> {
    let mut steps = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let at = format!("{name}:{}", k + 1);
        let command = command(line).map_err(|e| anyhow!("{at}: {e}"))?;
        steps.push(Step { at, text: line.to_owned(), command });
    }
    Ok(steps)
}

fn command(line: &str) -> Result<Command> {
    let (word, rest) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
    let rest = rest.trim();
    let need = |what: &str| -> Result<String> {
        if rest.is_empty() {
            bail!("`{word}` needs {what}");
        }
        Ok(rest.to_owned())
    };
    let on_off = |s: &str| match s {
        "on" => Ok(true),
        "off" => Ok(false),
        _ => Err(anyhow!("`{word}` takes on or off, not `{s}`")),
    };
    Ok(match word {
        "frames" => Command::Frames(
            need("a count")?.parse().map_err(|_| anyhow!("`frames` takes a whole number, not `{rest}`"))?,
        ),
        "set" | "set-b" | "set-c" | "set-d" => {
            let assignment = need("name=value")?;
            if !assignment.contains('=') {
                bail!("`{word} {assignment}`: not name=value");
            }
            let panel = ["set", "set-b", "set-c", "set-d"].iter().position(|w| *w == word).unwrap_or(0);
            Command::Set { panel, assignment }
        }
        "technique" => Command::Technique(need("a technique")?),
        "split" => match need("a technique (up to three) or off")?.as_str() {
            "off" => Command::Split(Vec::new()),
            t => {
                let names: Vec<String> = t.split_whitespace().map(str::to_owned).collect();
                if names.len() > super::MAX_PANELS - 1 {
                    bail!("`split` takes at most {} techniques (B, C, D), not {}", super::MAX_PANELS - 1, names.len());
                }
                Command::Split(names)
            }
        },
        "material" => Command::Material(need("a material")?),
        "model" => Command::Model(need("a model")?),
        "view" => {
            let name = need("a view")?;
            Command::View(
                View::parse(&name)
                    .ok_or_else(|| anyhow!("unknown view `{name}`; views are: {}", View::names()))?,
            )
        }
        "debug" => {
            let name = need("an output mode")?;
            Command::Debug(OutputMode::parse(&name).ok_or_else(|| {
                anyhow!("unknown output mode `{name}`; modes are: {}", OutputMode::names().join(", "))
            })?)
        }
        "difference" => Command::Difference(on_off(&need("on or off")?)?),
        "screenshot" => Command::Screenshot(PathBuf::from(need("a file")?)),
        "window-screenshot" => Command::WindowScreenshot(PathBuf::from(need("a file")?)),
        "wait" => {
            let mut parts =
                need("error or reload")?.split_whitespace().map(str::to_owned).collect::<Vec<_>>();
            let seconds = match parts.len() {
                1 => 30.0,
                2 => parts
                    .pop()
                    .and_then(|s| s.parse::<f64>().ok())
                    .filter(|s| *s > 0.0 && *s <= 3600.0)
                    .ok_or_else(|| anyhow!("`wait`: the timeout is seconds, between 0 and 3600"))?,
                _ => bail!("`wait` takes what to wait for and a timeout in seconds"),
            };
            let until = match parts[0].as_str() {
                "error" => WaitFor::Error,
                "reload" => WaitFor::Reload,
                other => bail!("`wait {other}`: wait for error or reload"),
            };
            Command::Wait { until, timeout: Duration::from_secs_f64(seconds) }
        }
        "inspect" => match need("X,Y or off")?.as_str() {
            "off" => Command::Inspect(None),
            xy => {
                let bad = || anyhow!("`inspect` takes X,Y (whole numbers from a panel's top-left corner) or off, not `{xy}`");
                let (x, y) = xy.split_once(',').ok_or_else(bad)?;
                Command::Inspect(Some((x.trim().parse().map_err(|_| bad())?, y.trim().parse().map_err(|_| bad())?)))
            }
        },
        "time" => {
            let t = need("seconds")?;
            Command::Time(
                t.parse::<f32>()
                    .ok()
                    .filter(|t| t.is_finite())
                    .ok_or_else(|| anyhow!("`time` takes seconds, not `{t}`"))?,
            )
        }
        "print" => match rest {
            "values" => Command::PrintValues,
            "inspection" => Command::PrintInspection,
            _ => bail!("`print` prints values or inspection, not `{rest}`"),
        },
        _ => bail!(
            "unknown command `{word}`; commands are: frames, set, set-b, set-c, set-d, technique, split, material, model, \
             view, debug, difference, screenshot, window-screenshot, wait, time, inspect, print"
        ),
    })
}

impl super::App {
    /// Runs the script's commands up to the next that needs a frame drawn.
    pub(super) fn step_script(&mut self) -> Result<()> {
        while let Some(step) = self.script.steps.front().cloned() {
            let at = |e: String| anyhow!("{}: {e}", step.at);
            match &step.command {
                Command::Frames(n) => {
                    if self.script.frames < *n {
                        self.script.frames += 1;
                        return Ok(());
                    }
                    self.script.frames = 0;
                }
                Command::Set { panel, assignment } => {
                    // A technique or split asked for by an earlier line comes first.
                    self.apply()?;
                    let Some(live) = &self.live else { return Ok(()) };
                    let effect = match panel {
                        0 => live.effect.effect(),
                        k => match live.others.get(k - 1) {
                            Some(o) => o.effect(),
                            None => {
                                let letter = super::app::panel_letter(*k);
                                return Err(at(format!(
                                    "set-{} needs panel {letter} (split with {k} technique{} first)",
                                    letter.to_ascii_lowercase(),
                                    if *k > 1 { "s" } else { "" }
                                )));
                            }
                        },
                    };
                    let (name, value) = effect.parse_assignment(assignment).map_err(|e| at(e.to_string()))?;
                    if *panel > 0 {
                        self.split.values[panel - 1].insert(name, value);
                        self.requests.panel_values[panel - 1] = true;
                    } else {
                        self.show.values.insert(name, value);
                        self.requests.values = true;
                    }
                }
                Command::Technique(t) => self.requests.technique = Some(technique_dir(t).map_err(at)?),
                Command::Split(names) => {
                    let dirs =
                        names.iter().map(|t| technique_dir(t)).collect::<Result<Vec<_>, _>>().map_err(at)?;
                    self.requests.panels = Some(dirs)
                }
                // Checked here, so that a material or model that does not load stops the
                // script at its line instead of being echoed as done.
                Command::Material(m) => {
                    crate::assets::Material::resolve(m).map_err(|e| at(e.to_string()))?;
                    self.requests.material = Some(m.clone())
                }
                Command::Model(m) => {
                    crate::assets::resolve_model(m).map_err(|e| at(e.to_string()))?;
                    self.requests.model = Some(m.clone())
                }
                Command::View(v) => {
                    let aspect = self.view_aspect();
                    self.show.scene.camera = v.framing_at(&self.show.mesh, aspect)
                }
                Command::Debug(m) => self.requests.mode = Some(*m),
                Command::Difference(on) => self.split.difference = *on,
                Command::Screenshot(path) | Command::WindowScreenshot(path) => {
                    let output = Output::check(path, &[Format::Png]).map_err(|e| at(e.to_string()))?;
                    let whole = matches!(step.command, Command::WindowScreenshot(_));
                    // Taken while this frame is drawn; the command is done when it is written.
                    self.script.shot = Some((output, whole));
                    return Ok(());
                }
                Command::Wait { until, timeout } => {
                    let started = *self.script.wait_started.get_or_insert_with(Instant::now);
                    let Some(live) = &self.live else { return Ok(()) };
                    let done = match until {
                        WaitFor::Error => {
                            live.effect.error.is_some() || live.others.iter().any(|o| o.error.is_some())
                        }
                        WaitFor::Reload => self.reloads > self.script.reload_mark,
                    };
                    if !done {
                        if started.elapsed() > *timeout {
                            return Err(at(format!(
                                "waited {:.0} s and it did not happen",
                                timeout.as_secs_f64()
                            )));
                        }
                        return Ok(());
                    }
                    self.script.wait_started = None;
                }
                Command::Time(t) => {
                    self.show.clock = false;
                    self.show.scene.time = *t;
                }
                Command::Inspect(pixel) => {
                    self.inspecting.on = pixel.is_some();
                    self.inspecting.pixel = *pixel;
                }
                Command::PrintInspection => match (&self.inspecting.plot, &self.inspecting.message) {
                    (Some((_, lines)), _) => {
                        for line in lines {
                            println!("inspection: {line}");
                        }
                    }
                    (None, Some(m)) => println!("inspection: {m}"),
                    (None, None) => println!("inspection: none (inspect X,Y first, then draw a frame)"),
                },
                Command::PrintValues => {
                    let mut values: Vec<String> =
                        self.show.values.iter().map(|(k, v)| format!("{k}={}", v)).collect();
                    values.sort();
                    println!("values: {}", values.join(" "));
                }
            }
            self.finish_step();
        }
        Ok(())
    }

    /// The script's current command is done: say so, and go on to the next.
    pub(super) fn finish_step(&mut self) {
        if let Some(step) = self.script.steps.pop_front() {
            println!("script: {}", step.text);
            let _ = std::io::stdout().flush();
            self.script.reload_mark = self.reloads;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_script_parses_and_a_bad_line_is_named() {
        let steps = parse(
            "s.txt",
            "# a session\nframes 3\nset depth_scale=0.1 # deeper\n\nwait reload 5\ndebug steps\nsplit off\nsplit relief pom cone\nset-d depth_scale=0.2\ninspect 12,34\nprint inspection\n",
        )
        .unwrap();
        assert_eq!(steps.len(), 9);
        assert_eq!(steps[0].command, Command::Frames(3));
        assert_eq!(steps[1].command, Command::Set { panel: 0, assignment: "depth_scale=0.1".into() });
        assert_eq!(steps[1].at, "s.txt:3");
        assert_eq!(
            steps[2].command,
            Command::Wait { until: WaitFor::Reload, timeout: Duration::from_secs(5) }
        );
        assert_eq!(steps[3].command, Command::Debug(OutputMode::Steps));
        assert_eq!(steps[4].command, Command::Split(Vec::new()));
        assert_eq!(steps[5].command, Command::Split(vec!["relief".into(), "pom".into(), "cone".into()]));
        assert_eq!(steps[6].command, Command::Set { panel: 3, assignment: "depth_scale=0.2".into() });
        assert_eq!(steps[7].command, Command::Inspect(Some((12, 34))));
        assert_eq!(steps[8].command, Command::PrintInspection);
        for (bad, says) in [
            ("frames x", "whole number"),
            ("debug heat", "modes are: color, hit, steps, normal, shadow"),
            ("wait forever", "wait for error or reload"),
            ("wait reload -1", "timeout"),
            ("jump", "unknown command `jump`"),
            ("set depth", "name=value"),
            ("view top", "views are"),
            ("split a b c d", "at most 3 techniques"),
            ("inspect 3", "takes X,Y"),
        ] {
            let e = parse("s.txt", &format!("frames 1\n{bad}")).unwrap_err().to_string();
            assert!(e.starts_with("s.txt:2: ") && e.contains(says), "{bad}: {e}");
        }
    }
}
