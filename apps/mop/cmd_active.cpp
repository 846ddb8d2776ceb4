// mop active learn|recognize: the chapter-3 pieces on their own — explore the objects and keep
// an object memory (sec. 3.4), then recognise one held object by turning it (sec. 3.5).

#include <iostream>

#include "active_options.hpp"
#include "bind_options.hpp"
#include "cli.hpp"
#include "info_kinds.hpp"
#include "mop/active/memory_database.hpp"
#include "mop/active/runs.hpp"

namespace mop::cli {

namespace {

using namespace mop::active;

void registerLearn(CLI::App* group, const GlobalOptions& g) {
  auto a = std::make_shared<LearnRun>();
  auto json = std::make_shared<bool>(false);
  auto* learn = group->add_subcommand(
      "learn", "explore every object of the world (sec. 3.4) and write the object memory");
  addWorldOptions(learn, a->world);
  bindOptions(learn, *a);
  auto* out = learn->add_option("--out", a->out, "object memory file to write (JSON, replaced)");
  auto* db = learn->add_option(
      "--memory", a->memory,
      "object memory database (SQLite) to add the objects to, created when absent: each object "
      "is committed when it is learned, objects already in it are skipped (a rerun resumes)");
  out->excludes(db);
  learn->add_flag("--json", *json, "print a summary as JSON on stdout");
  learn->callback([a, json, &g]() {
    const Json j = runLearn(*a, g.progress());
    if (*json)
      printJson(j);
    else
      std::cout << learnSummaryText(j);
  });
}

void registerExport(CLI::App* group) {
  struct Args {
    std::string memory, out;
  };
  auto a = std::make_shared<Args>();
  auto* ex = group->add_subcommand(
      "export", "write an object memory (database or JSON) as the JSON export format");
  ex->add_option("MEMORY", a->memory, "object memory written by mop active learn")->required();
  ex->add_option("--out", a->out, "JSON file to write")->required();
  ex->callback([a]() {
    const ObjectMemory memory = ObjectMemory::load(a->memory);  // IoError names the file
    memory.save(a->out);
    std::cout << "exported " << memory.size() << " objects, " << memory.keyframeCount()
              << " keyframes -> " << a->out << "\n";
  });
}

void registerRecognize(CLI::App* group) {
  auto a = std::make_shared<RecognizeRun>();
  auto json = std::make_shared<bool>(false);
  auto* rec = group->add_subcommand(
      "recognize", "put one object into the hand and recognise it by turning it (sec. 3.5)");
  rec->add_option("MEMORY", a->memory,
                  "object memory written by mop active learn (database or JSON)")
      ->required();
  addWorldOptions(rec, a->world);
  addRecognizerOptions(rec, a->recognizer);
  bindOptions(rec, *a);
  rec->add_flag("--json", *json, "print the trial as JSON on stdout");
  rec->callback([a, json]() {
    const TrialRecord record = runRecognize(*a);
    if (*json)
      printJson(record.toJson());
    else
      std::cout << record.summaryText();
  });
}

}  // namespace

Json describeObjectMemory(const std::string& path) { return describeMemoryFile(path); }

void registerActiveToolsCommand(CLI::App& app, const GlobalOptions& g) {
  auto* group = topCommand(app, "active");
  registerLearn(group, g);
  registerRecognize(group);
  registerExport(group);
}

}  // namespace mop::cli
