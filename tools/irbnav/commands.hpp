#pragma once
// Each subcommand registers its options on the parser and returns the action that runs it.
#include <functional>

#include <CLI/CLI.hpp>

namespace irbnav::tools {

/// The action of a parsed subcommand: returns the process exit code.
using CommandAction = std::function<int()>;

/// `irbnav selfcheck`: a synthetic trajectory through the strapdown, with its error printed.
CommandAction addSelfcheckCommand(CLI::App& app);

/// `irbnav decode FILE`: a GX3-35 capture through the driver's receive path, with statistics and CSV.
CommandAction addDecodeCommand(CLI::App& app);

/// `irbnav devices`: MicroStrain sensors on USB with their tty.
CommandAction addDevicesCommand(CLI::App& app);

/// `irbnav info --port P`: identify a GX3-35 and print its settings, non-destructively.
CommandAction addInfoCommand(CLI::App& app);

/// `irbnav capture --port P --out F`: record a live session through the recording decorator.
CommandAction addCaptureCommand(CLI::App& app);

/// `irbnav phone FILE`: a phone app's recording through the phone reader and merge.
CommandAction addPhoneCommand(CLI::App& app);

/// `irbnav emulate --link PATH`: a GX3-35 on a pseudo-terminal.
CommandAction addEmulateCommand(CLI::App& app);

/// `irbnav replay --imu F --fixes F`: the navigator over a recording with late fixes.
CommandAction addReplayCommand(CLI::App& app);

/// `irbnav fixes --truth REF`: IRB-like fixes from a reference trajectory.
CommandAction addFixesCommand(CLI::App& app);

/// `irbnav eval --truth REF --traj T`: the paper's accuracy figures.
CommandAction addEvalCommand(CLI::App& app);

/// `irbnav sim --out DIR`: a simulated walk with truth, IMU CSV, MIP capture and fixes.
CommandAction addSimCommand(CLI::App& app);

/// `irbnav table --imu F --truth REF`: the paper's Tables 3-7 in one run.
CommandAction addTableCommand(CLI::App& app);

/// `irbnav demo`: sim, replay through the MIP path, table; no input files.
CommandAction addDemoCommand(CLI::App& app);

/// `irbnav import-tyrex RUN MOCAP --out DIR`: a Tyrex walk as irbnav files.
CommandAction addImportTyrexCommand(CLI::App& app);

/// `irbnav denoise --imu F --out F`: wavelet denoising of a whole recording.
CommandAction addDenoiseCommand(CLI::App& app);

/// `irbnav run --port P --key K`: navigate live (docs/live.md).
CommandAction addRunCommand(CLI::App& app);

/// `irbnav send-fix --fixes F --key K`: fixes as signed datagrams, paced (docs/live.md).
CommandAction addSendFixCommand(CLI::App& app);

/// `irbnav send-imu --imu F --to ADDR`: a recording streamed as a phone would (docs/live.md).
CommandAction addSendImuCommand(CLI::App& app);

/// `irbnav listen --from ADDR`: the solution stream received, counted, and measured against a truth.
CommandAction addListenCommand(CLI::App& app);

/// `irbnav noise --imu F`: RMS and Allan deviation of a static recording.
CommandAction addNoiseCommand(CLI::App& app);

/// `irbnav stream-lags --imu F --truth REF`: a phone's per-stream time lags against a reference.
CommandAction addStreamLagsCommand(CLI::App& app);

/// `irbnav lever-arm --imu F --truth REF`: the IMU-to-reference lever arm from a walk with both.
CommandAction addLeverArmCommand(CLI::App& app);

/// `irbnav steps --imu F`: the walker's steps and cadence, checked against a reference when given.
CommandAction addStepsCommand(CLI::App& app);

}  // namespace irbnav::tools
