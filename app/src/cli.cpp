#include "semanticmesh/app/cli.hpp"

#include <iostream>

#include "commands.hpp"

namespace semanticmesh::app {

void print_diagnostics(const Diagnostics& diagnostics) {
  for (const Diagnostic& d : diagnostics)
    std::cerr << format(d) << '\n';
}

int run_cli(int argc, char** argv) {
  CLI::App app{
      "SemanticMesh: fuses semantic components (windows, doors, balconies) into "
      "photogrammetric building meshes and writes OBJ / glTF / 3D Tiles with the semantics "
      "attached.",
      "semanticmesh"};
  app.set_version_flag("--version", "semanticmesh 0.1.0");
  app.require_subcommand(1);
  app.footer(
      "Exit status: 0 success, 1 input error, 2 usage error.\n"
      "Run `semanticmesh <command> --help` for a command's options.");

  int exit_code = kExitOk;
  add_info_command(app, exit_code);
  add_convert_command(app, exit_code);
  add_synth_command(app, exit_code);
  add_split_command(app, exit_code);
  add_run_command(app, exit_code);
  add_merge_command(app, exit_code);
  add_fuse_command(app, exit_code);
#ifdef SEMANTICMESH_HAVE_EVAL
  add_compare_command(app, exit_code);  // eval/ is optional (SEMANTICMESH_EVAL)
#endif
  add_view_command(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message
    return kExitUsageError;
  }
  return exit_code;
}

}  // namespace semanticmesh::app
