// nurbs-merge: merges the shard results of one sweep (nurbs-stress or nurbs-verify with
// --shard K/N --json) into the result the unsharded run would have written, after checking
// that they are exactly its N shards. Exit codes: 0 every case or run passed, 1 a failure in
// some shard, 2 a set that is not one whole sweep (one line naming the file or shard).

#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "merge.hpp"
#include "nurbs_io/output_file.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "nurbs-merge: merge the shard results of one sweep (--shard K/N --json) into the unsharded run's result.\n"
      "Refuses a missing, duplicated or foreign shard. Exit 0 all passed, 1 a failure, 2 not one sweep."};
  std::vector<std::string> files;
  std::string json_out;
  app.add_option("files", files, "The shard results, every shard of the sweep once")->required();
  app.add_option("--json", json_out, "Write the merged result here (nurbs-report reads a merged verify result)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "nurbs-merge: %s (see --help)\n", e.what());
    return 2;
  }
  try {
    if (!json_out.empty()) nurbs_io::refuse_collisions({{"--json", json_out}}, files);
    const nurbs_merge::Merged merged = nurbs_merge::merge_shards(files);
    if (!json_out.empty()) nurbs_io::write_file(json_out, merged.doc.dump(1) + "\n", "--json");
    std::printf("%s\n", merged.summary.c_str());
    return merged.failures ? 1 : 0;
  } catch (const std::exception& e) {  // SweepError, OutputError: one line each
    std::fprintf(stderr, "nurbs-merge: %s\n", e.what());
    return 2;
  }
}
