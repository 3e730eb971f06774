// The `animcurve` command line: parses it with CLI11 and runs one subcommand (main.cpp calls it).
// Exit status 2 for every usage error, as for an invalid scene.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <new>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "cli.hpp"
#include "edit_command.hpp"
#include "export_command.hpp"
#include "view_command.hpp"

namespace {

using namespace animcurve::cli;

// --animation: which animation of a glTF file, or of a file read through assimp, the command
// reads.
void add_animation(CLI::App* cmd, std::string& animation) {
  cmd->add_option("--animation", animation,
                  "For a glTF file or one read through assimp (FBX, BVH, Collada, .x, ...): the "
                  "animation, by its name, else its index [default: the first]");
}

void add_scene(CLI::App* cmd, std::string& scene, animcurve::GltfOptions& gltf) {
  cmd->add_option("SCENE", scene,
                  "Scene file (JSON, format version 1 or 2), glTF 2.0 file (.gltf, .glb; "
                  "recognised by its content), Maya .anim file (by its name), a file assimp "
                  "reads by its extension (.fbx, .bvh, .dae, .x, .3ds, .lws, ...: "
                  "docs/interop.md), or - for standard input")
      ->required();
  add_animation(cmd, gltf.animation);
}

// The options every subcommand that writes a file or chooses channels shares.
void add_force(CLI::App* cmd, bool& force) {
  cmd->add_flag("--force", force,
                "-o may replace a file without write permission, or write a hard-linked file "
                "in place");
}
void add_channels(CLI::App* cmd, std::vector<std::string>& channels) {
  cmd->add_option("--channels", channels,
                  "Only these channels, in this order, comma-separated [default: all]")
      ->delimiter(',');
}

// Stores a number option into an optional so "not given" stays distinguishable from any value.
CLI::Option* add_number(CLI::App* cmd, const std::string& name, std::optional<double>& target,
                        const std::string& help) {
  return cmd->add_option_function<double>(
      name, [&target](const double& v) { target = v; }, help);
}

constexpr std::string_view kSubcommands[] = {"eval",   "check",  "plot", "view",
                                             "edit",   "export", "import", "bake"};

// The first argument names the subcommand unless it is an option (--help, --version): an
// unknown name is refused here with a suggestion, before CLI11 would only say that a
// subcommand is required.
bool check_subcommand_name(int argc, char** argv) {
  if (argc < 2) {
    print_error(
        "a subcommand is required: eval, check, plot, view, edit, export, import or bake (see "
        "'animcurve --help')");
    return false;
  }
  const std::string_view name = argv[1];
  if (name == "-h" || name == "--help" || name == "--version") return true;
  if (!name.empty() && name[0] == '-') {
    print_error("unknown option '" + std::string(name) +
                "': the subcommand comes first (see 'animcurve --help')");
    return false;
  }
  for (std::string_view sub : kSubcommands) {
    if (sub == name) return true;
  }
  const std::string_view best = animcurve::closest_name(name, kSubcommands);
  std::string message = "unknown subcommand '" + std::string(name) + "'";
  if (!best.empty()) {
    message += "; did you mean '" + std::string(best) + "'?";
  } else {
    message +=
        " (the subcommands are eval, check, plot, view, edit, export, import and bake; see "
        "'animcurve --help')";
  }
  print_error(message);
  return false;
}

// For arguments CLI11 did not expect: the first that looks like an option the subcommand does
// not have ("unknown option '--fsp'; did you mean '--fps'?"), else the unexpected arguments in
// the order given. Empty when argv has no subcommand to ask.
std::string unexpected_arguments_message(CLI::App& app, int argc, char** argv) {
  if (argc < 2) return {};
  CLI::App* sub = nullptr;
  try {
    sub = app.get_subcommand(argv[1]);
  } catch (const CLI::OptionNotFound&) {
    return {};
  }
  std::vector<std::string> names;
  for (const CLI::Option* opt : sub->get_options()) {
    for (const std::string& l : opt->get_lnames()) names.push_back("--" + l);
    for (const std::string& s : opt->get_snames()) names.push_back("-" + s);
  }
  const std::vector<std::string_view> views(names.begin(), names.end());
  for (int i = 2; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;
    if (arg.size() < 2 || arg[0] != '-') continue;
    double number = 0;
    const auto [end, error] = std::from_chars(arg.data(), arg.data() + arg.size(), number);
    if (error == std::errc() && end == arg.data() + arg.size()) continue;  // a negative value
    const std::string name(arg.substr(0, arg.find('=')));
    if (sub->get_option_no_throw(name) != nullptr) continue;
    std::string message = "unknown option '" + name + "'";
    // A one-letter option is one letter from every other: no guess for those.
    const bool short_option = name.size() == 2;
    if (const std::string_view best = animcurve::closest_name(name, views);
        !short_option && !best.empty()) {
      return message + "; did you mean '" + std::string(best) + "'?";
    }
    return message + " (see 'animcurve " + sub->get_name() + " --help')";
  }
  std::vector<std::string> extras = sub->remaining();
  if (extras.empty()) return {};
  std::string message = extras.size() == 1 ? "unexpected argument " : "unexpected arguments ";
  for (std::size_t k = 0; k < extras.size(); ++k) {
    message += (k == 0 ? "'" : ", '") + extras[k] + "'";
  }
  return message + " (see 'animcurve " + sub->get_name() + " --help')";
}

// --times T1,T2,... (the option may be repeated): every item a finite number. Prints the
// error and returns false for an empty list, an empty item or one that is not a number.
bool parse_times(const std::vector<std::string>& texts, std::vector<double>& times) {
  for (const std::string& text : texts) {
    const std::string shown = "--times '" + text + "'";
    if (text.find_first_not_of(" \t") == std::string::npos) {
      print_error(shown + ": no times given (--times T1,T2,...)");
      return false;
    }
    std::size_t begin = 0, index = 1;
    for (;; ++index) {
      const std::size_t comma = std::min(text.find(',', begin), text.size());
      std::string_view item(text.data() + begin, comma - begin);
      while (!item.empty() && (item.front() == ' ' || item.front() == '\t')) item.remove_prefix(1);
      while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
      if (item.empty()) {
        print_error(shown + ": time " + std::to_string(index) + " is empty");
        return false;
      }
      double t = 0;
      const std::string_view digits = item.front() == '+' ? item.substr(1) : item;
      const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), t);
      if (error != std::errc() || end != digits.data() + digits.size() || digits.empty()) {
        print_error(shown + ": '" + std::string(item) + "' is not a number");
        return false;
      }
      if (!std::isfinite(t)) {
        print_error(shown + ": '" + std::string(item) + "' is not a finite number");
        return false;
      }
      times.push_back(t);
      if (comma == text.size()) break;
      begin = comma + 1;
    }
  }
  return true;
}

int run(int argc, char** argv) {
  if (!check_subcommand_name(argc, argv)) return kExitInvalid;
  CLI::App app{
      "animcurve: evaluate, check, plot and view keyframe-animation scenes (JSON channels θ(t)).",
      "animcurve"};
  app.set_version_flag("--version", std::string("animcurve ") + ANIMCURVE_VERSION,
                       "Print the version and exit");
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 fine, 1 a looping scene pops (check), 2 invalid scene or usage.\n"
      "Examples:\n"
      "  animcurve eval samples/walk_cycle.json --fps 10\n"
      "  animcurve check samples/walk_cycle.json --loop\n"
      "  animcurve plot samples/curve_gallery.json -o gallery.svg\n"
      "  animcurve view samples/walk_cycle.json -o walk_cycle.html\n"
      "  animcurve export samples/robot_arm.glb -o robot_arm.gltf\n"
      "  animcurve bake samples/walk_cycle.json -o walk_cycle.acb\n"
      "Run 'animcurve SUBCOMMAND --help' for the options of each.");

  EvalOptions eval;
  CLI::App* eval_cmd = app.add_subcommand(
      "eval",
      "Evaluate channels at frames k/fps from --start to --end (both included) or at the given "
      "--times; print CSV (time,<channels...>) or JSON. Values are the exact double-precision "
      "ones, each the shortest decimal that reads back to the same double; --runtime prints "
      "the float runtime Sampler's instead (what a game gets). With --runtime SCENE may be a "
      "baked Sampler (animcurve bake; recognised by its content): its channel names, duration "
      "and fps come from the file.");
  add_scene(eval_cmd, eval.scene, eval.gltf);
  add_number(eval_cmd, "--fps", eval.fps, "Frames per second [default: the scene's \"fps\"]");
  add_number(eval_cmd, "--start", eval.start, "First frame time in seconds [default: 0]");
  add_number(eval_cmd, "--end", eval.end,
             "Last frame time in seconds [default: the scene's \"duration\"]");
  std::vector<std::string> times_text;
  CLI::Option* times_opt =
      eval_cmd
          ->add_option("--times", times_text,
                       "Evaluate at these times instead of frames, comma-separated (T1,T2,...)")
          ->allow_extra_args(false);
  add_channels(eval_cmd, eval.channels);
  CLI::Option* eval_format =
      eval_cmd
          ->add_option("--format", eval.format,
                       "Output format [default: what -o's extension names (.csv, .json), else "
                       "csv]")
          ->check(CLI::IsMember({"csv", "json"}));
  CLI::Option* runtime_flag =
      eval_cmd->add_flag("--runtime", eval.runtime,
                         "Print what the float runtime Sampler returns (each value the shortest "
                         "text of its float) instead of the exact double values");
  eval_cmd
      ->add_option("--kernel", eval.kernel,
                   "The instruction set of --runtime's hot loop: the best the CPU has (auto), "
                   "or one by name (an error when the CPU lacks it); avx512 and avx2 give the "
                   "same floats, portable may differ from them by an ulp or two")
      ->check(CLI::IsMember({"auto", "avx512", "avx2", "portable"}))
      ->needs(runtime_flag)
      ->capture_default_str();
  eval_cmd->add_option("-o,--output", eval.output,
                       "Write to FILE (complete or not at all) [default: standard output]");
  add_force(eval_cmd, eval.force);
  eval_cmd->footer(
      "Examples:\n"
      "  animcurve eval samples/walk_cycle.json --fps 10 --channels "
      "hips.rotate_z,hips.translate_y\n"
      "  animcurve eval samples/pendulum.json --times 0,0.25,0.5 --format json\n"
      "  animcurve eval samples/walk_cycle.json --fps 60 --runtime   # the game's float values\n"
      "  animcurve bake samples/walk_cycle.json -o walk.acb && animcurve eval walk.acb --runtime "
      "--fps 60\n"
      "  cat samples/pendulum.json | animcurve eval - -o values.csv");

  CheckOptions check;
  CLI::App* check_cmd = app.add_subcommand(
      "check",
      "Validate a scene and report per channel its curve type, keys, time range, monotonic-time "
      "repairs, a dropped closing key and, for a loop, the continuity of the seam (discontinuous "
      "| C0 | C1 | C2) with the jumps in θ, θ′ and θ″ (a jump within the seam's tolerance, "
      "1e-6 of max(1, |left|, |right|), is printed as 0); and the sign flips of quaternion "
      "tracks, consecutive keys on opposite hemispheres (q and -q are the same rotation, not a "
      "pop). Exit 0 fine, 1 a pop at the seam (with "
      "--strict also a kink or any repair), 2 invalid scene.");
  add_scene(check_cmd, check.scene, check.gltf);
  // A flag function runs only when a flag is given, so that the scene's "loop" stays the
  // default; each --loop counts +1, each --no-loop (or --loop=false) −1.
  check_cmd->add_flag_function(
      "--loop,!--no-loop", [&check](std::int64_t count) { check.loop = count > 0; },
      "Check the seam as if played as a loop (--loop, --loop=true) or not (--no-loop, "
      "--loop=false) [default: the scene's \"loop\"]");
  check_cmd->add_flag("--strict", check.strict,
                      "Also fail (exit 1) on a C0 seam (a kink) or any repair");
  check_cmd->add_option("--format", check.format, "Report format")
      ->check(CLI::IsMember({"text", "json"}))
      ->capture_default_str();
  check_cmd->footer(
      "Examples:\n"
      "  animcurve check samples/walk_cycle.json --loop\n"
      "  animcurve check samples/bouncing_ball.json --loop   # exit status 1: as a loop it pops\n"
      "  animcurve check samples/regression_demo.json --strict --format json   # exit status 1: "
      "repairs");

  PlotCommandOptions plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot",
      "Draw the channels as an SVG graph-editor view: one panel per channel (or all in one with "
      "--overlay) with the curve, its keys and handles, B-spline control points, phantom keys "
      "(faded), extrapolation (dashed), the window [0, L] and the units of the scene's "
      "extras.units on the value axis. A quaternion track's components are its normalised "
      "rotation, as eval prints it, drawn without the cliffs of stored sign flips (possibly "
      "as -q).");
  add_scene(plot_cmd, plot.scene, plot.gltf);
  plot_cmd->add_option("-o,--output", plot.output, "SVG file to write (complete or not at all)")
      ->required();
  plot_cmd
      ->add_option("--format", plot.format,
                   "svg: write SVG whatever -o's extension [default: -o must end in .svg]")
      ->check(CLI::IsMember({"svg"}));
  add_force(plot_cmd, plot.force);
  add_channels(plot_cmd, plot.channels);
  add_number(plot_cmd, "--start", plot.start,
             "Left edge of the time axis [default: 0 or the first key or handle, less a margin]");
  add_number(plot_cmd, "--end", plot.end,
             "Right edge of the time axis [default: the duration or the last key or handle, "
             "plus a margin]");
  plot_cmd->add_option("--width", plot.width, "Picture width in pixels")
      ->check(CLI::Range(200, 20000))
      ->capture_default_str();
  plot_cmd
      ->add_option("--height", plot.height,
                   "Picture height in pixels (0: from the panels); a height too small for the "
                   "panels is an error that names the least height they fit in")
      ->check(CLI::Range(0, 200000))
      ->capture_default_str();
  plot_cmd->add_flag("--overlay", plot.overlay,
                     "All the chosen channels in one panel, each in its own colour, with a "
                     "legend naming them");
  plot_cmd->add_option("--title", plot.title, "Title of the picture [default: the scene's name]");
  plot_cmd->footer(
      "Examples:\n"
      "  animcurve plot samples/curve_gallery.json -o gallery.svg\n"
      "  animcurve plot samples/walk_cycle.json -o hips.svg --channels hips.rotate_z --start -1 "
      "--end 3\n"
      "  animcurve plot samples/walk_cycle.json -o legs.svg --overlay --channels "
      "thigh_l.rotate_x,thigh_r.rotate_x,knee_l.rotate_x,knee_r.rotate_x");

  ViewCommandOptions view;
  CLI::App* view_cmd = app.add_subcommand(
      "view",
      "Write one self-contained HTML page (no network access) that shows every channel in an "
      "interactive graph editor: a channel list to show, hide and filter them, normalise, zoom "
      "and pan (wheel, drag), a time cursor reading out each channel's exact value, and a play "
      "head over [0, L]. Quaternion tracks show their normalised rotation (possibly as -q) or, "
      "chosen in the page, Euler angles in degrees in any rotation order. Open the file in any "
      "current browser.");
  add_scene(view_cmd, view.scene, view.gltf);
  view_cmd
      ->add_option("-o,--output", view.output,
                   "HTML file to write (complete or not at all); - for standard output")
      ->required();
  view_cmd
      ->add_option("--format", view.format,
                   "html: write HTML whatever -o's extension [default: -o must end in .html or "
                   ".htm]")
      ->check(CLI::IsMember({"html"}));
  add_force(view_cmd, view.force);
  add_channels(view_cmd, view.channels);
  add_number(view_cmd, "--start", view.start,
             "Left edge of the time range shown at first [default: 0 or the first key, less a "
             "margin]");
  add_number(view_cmd, "--end", view.end,
             "Right edge of the time range shown at first [default: the duration or the last "
             "key, plus a margin]; the page holds the curves for half that range again on "
             "either side");
  view_cmd->footer(
      "Examples:\n"
      "  animcurve view samples/walk_cycle.json -o walk_cycle.html\n"
      "  animcurve view samples/dcc_curves.json -o dcc.html --channels easing.all,interp.mixed\n"
      "  animcurve view samples/pendulum.json -o pendulum.html --start -2 --end 6\n"
      "  cat samples/bouncing_ball.json | animcurve view - -o ball.html");

  EditCommandOptions edit;
  CLI::App* edit_cmd = app.add_subcommand(
      "edit",
      "Edit a scene in the browser: a local server (127.0.0.1 unless --host) serves the view's "
      "graph editor, where keys, handles and control points are dragged, inserted and deleted, "
      "interpolations, tangents, curve types and channels changed, with undo and redo; the "
      "engine rebuilds every edited channel and draws what it computes. Ctrl-S in the page "
      "saves SCENE by the -o rules (atomic, the previous content kept as SCENE~). Prints the "
      "page's address with its token; stop with Ctrl-C (exit 0). docs/editor.md.");
  edit_cmd
      ->add_option("SCENE", edit.scene,
                   "Scene file to edit (created by the first save when missing), or a glTF, "
                   "Maya .anim or assimp file to read (saved only with --save-as)")
      ->required();
  add_animation(edit_cmd, edit.gltf.animation);
  edit_cmd->add_option("--port", edit.port, "Port to listen on [default: a free one]");
  edit_cmd->add_option("--host", edit.host,
                       "Address to listen on; anything but a loopback address lets other "
                       "machines reach the editor (the token still guards it)")
      ->capture_default_str();
  edit_cmd->add_flag("--no-browser", edit.no_browser,
                     "Only print the address: do not open it in a browser");
  edit_cmd->add_flag("--force", edit.force, "Saving may replace a read-only file");
  edit_cmd->add_option_function<std::string>(
      "--save-as", [&edit](const std::string& v) { edit.save_as = v; },
      "Save to this scene file (format version 2) instead of SCENE; needed to save a file that "
      "is not an animcurve scene");
  edit_cmd->footer(
      "Examples:\n"
      "  animcurve edit samples/walk_cycle.json\n"
      "  animcurve edit new_scene.json --port 8080\n"
      "  animcurve edit samples/robot_arm.glb --save-as robot_arm.json --no-browser");

  ExportCommandOptions export_options;
  CLI::App* export_cmd = app.add_subcommand(
      "export",
      "Write the scene's animation as a glTF 2.0 file (.glb binary, else .gltf JSON with the "
      "buffer embedded): one node per NODE of tracks NODE.translation, NODE.rotation, "
      "NODE.scale or channels NODE.translate_x|y|z, NODE.rotate_x|y|z (Euler angles, composed "
      "into a quaternion), NODE.scale_x|y|z. Keys glTF holds as they are (all held, all linear, "
      "all cubic) are written exactly; everything else is baked into CUBICSPLINE keys within "
      "the tolerance. Prints the key counts and the largest deviation measured. With -o "
      "FILE.anim: Maya animation curves, every scalar channel with fixed tangents (exact "
      "where the curve is cubic in time; easing and slerp baked within the tolerance).");
  add_scene(export_cmd, export_options.scene, export_options.gltf);
  export_cmd
      ->add_option("-o,--output", export_options.output,
                   "File to write (complete or not at all): .glb for binary glTF, "
                   ".gltf for glTF JSON, .anim for Maya animation curves; - for standard "
                   "output (glTF JSON)")
      ->required();
  export_cmd
      ->add_option("--format", export_options.format,
                   "gltf, glb or anim, whatever -o's extension [default: what it names, "
                   ".gltf, .glb or .anim]")
      ->check(CLI::IsMember({"gltf", "glb", "anim"}));
  add_force(export_cmd, export_options.force);
  export_cmd
      ->add_option("--tolerance", export_options.tolerance,
                   "Baked keys deviate from the exact curve by at most REL x (1 + the "
                   "property's value range)")
      ->capture_default_str();
  export_cmd
      ->add_option("--rotation-order", export_options.rotation_order,
                   "The order Euler angles are applied in (xyz: X first, q = qz*qy*qx)")
      ->check(CLI::IsMember({"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"}))
      ->capture_default_str();
  export_cmd->add_flag("--strict", export_options.strict,
                       "Refuse (exit 2) channels that map to no node property instead of "
                       "skipping them with a warning");
  export_cmd->footer(
      "Examples:\n"
      "  animcurve export samples/robot_arm.glb -o robot_arm.gltf --tolerance 1e-6\n"
      "  animcurve export samples/bouncing_ball.json -o ball.anim\n"
      "  animcurve export samples/tracks.json -o tracks.glb --strict   # exit status 2: "
      "light.intensity maps to no node property");

  BakeOptions bake;
  CLI::App* bake_cmd = app.add_subcommand(
      "bake",
      "Compile a scene's channels into the float runtime Sampler once and write it as a baked "
      "file (docs/baked-format.md: versioned, checksummed, with the channel names, duration "
      "and fps) that a game loads with Sampler::load instead of compiling at start; 'animcurve "
      "eval --runtime FILE' samples it.");
  add_scene(bake_cmd, bake.scene, bake.gltf);
  bake_cmd->add_option("-o,--output", bake.output, "Baked file to write (complete or not at all)")
      ->required();
  add_force(bake_cmd, bake.force);
  add_number(bake_cmd, "--tolerance", bake.tolerance,
             "The relative accuracy bound the pieces are fitted to, 1e-07 to 0.01 [default: "
             "1e-05]");
  bake_cmd->footer(
      "Examples:\n"
      "  animcurve bake samples/walk_cycle.json -o walk_cycle.acb\n"
      "  animcurve bake samples/robot_arm.glb -o robot_arm.acb --tolerance 1e-6\n"
      "  animcurve bake samples/pendulum.json -o pendulum.acb && animcurve eval pendulum.acb "
      "--runtime --times 0,0.5");

  ImportCommandOptions import_options;
  CLI::App* import_cmd = app.add_subcommand(
      "import",
      "Read one animation of a glTF 2.0 file (.gltf or .glb) or of a file assimp reads (.fbx, "
      ".bvh, .dae, .x, ...) and write it as a scene file (format version 2): each animated node "
      "property a track NODE.translation, NODE.rotation or NODE.scale. A Maya .anim file's "
      "curves become key-form channels NODE.ATTRIBUTE.");
  import_cmd
      ->add_option("FILE", import_options.file,
                   "glTF file (.gltf or .glb), Maya .anim file, or a file assimp reads "
                   "(docs/interop.md)")
      ->required();
  import_cmd->add_option("-o,--output", import_options.output,
                         "Scene file to write (complete or not at all) [default: standard "
                         "output]");
  import_cmd
      ->add_option("--format", import_options.format,
                   "json: write the scene whatever -o's extension [default: -o must end in "
                   ".json]")
      ->check(CLI::IsMember({"json"}));
  add_animation(import_cmd, import_options.animation);
  add_force(import_cmd, import_options.force);
  import_cmd->footer(
      "Examples:\n"
      "  animcurve import samples/robot_arm.glb -o robot_arm.json\n"
      "  animcurve import samples/robot_arm.gltf --animation wave\n"
      "  animcurve export samples/bouncing_ball.json -o ball.anim && animcurve import ball.anim "
      "-o ball.json");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" that exit 0: CLI11 prints them.
    if (e.get_exit_code() == 0) {
      return app.exit(e, std::cout, std::cerr) == 0 ? kExitOk : kExitInvalid;
    }
    std::string help = "animcurve";
    if (argc > 1 && std::find(std::begin(kSubcommands), std::end(kSubcommands),
                              std::string_view(argv[1])) != std::end(kSubcommands)) {
      help += std::string(" ") + argv[1];
    }
    if (dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr) {
      if (const std::string message = unexpected_arguments_message(app, argc, argv);
          !message.empty()) {
        print_error(message);
        return kExitInvalid;
      }
    }
    print_error(std::string(e.what()) + " (see '" + help + " --help')");
    return kExitInvalid;
  }
  eval.times_given = times_opt->count() > 0;
  eval.format_given = eval_format->count() > 0;
  if (!parse_times(times_text, eval.times)) return kExitInvalid;

  if (eval_cmd->parsed()) return run_eval(eval);
  if (check_cmd->parsed()) return run_check(check);
  if (view_cmd->parsed()) return run_view(view);
  if (edit_cmd->parsed()) return run_edit(edit);
  if (export_cmd->parsed()) return run_export(export_options);
  if (import_cmd->parsed()) return run_import(import_options);
  if (bake_cmd->parsed()) return run_bake(bake);
  return run_plot(plot);
}

}  // namespace

namespace animcurve::cli {

int run_command(int argc, char** argv) {
  CommandGuard guard;  // signals, standard output's errors (output.hpp)
  try {
    return guard.finish(run(argc, argv));
  } catch (const std::bad_alloc&) {
    print_out_of_memory();
  } catch (const OutputStopped& stop) {
    return guard.finish(stop.status);
  } catch (const std::exception& e) {
    print_error(std::string("internal error: ") + e.what());
  }
  return kExitInvalid;
}

}  // namespace animcurve::cli
