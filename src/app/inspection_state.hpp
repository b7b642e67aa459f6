// The AppState's part for findings (issue 14): Inspect all and its colouring of the model, the
// Export BCF and Report buttons, and a BCF file read back (its topics, the one chosen). Plain
// data; the Controller's actions change it (controller_inspect.cpp, controller_bcf.cpp), the
// panels draw it (panel_inspect.cpp, panel_bcf.cpp).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "inspection_view.hpp"
#include "plumbline/bcf/bcf.hpp"
#include "plumbline/metric/inspect.hpp"

namespace plumbline::app {

struct InspectAllState {
  // Options the Inspection section offers (the rest are InspectOptions' defaults).
  double tolerance_m = 0.02;
  bool bcf_every_measured =
      false;  // Export BCF: a topic for every measured window, not only flagged

  // The run in progress, from InspectOptions::progress.
  bool running = false;
  int done = 0, total = 0;
  double seconds = 0;

  // The last finished run on the open project, and its colours.
  std::shared_ptr<const InspectionReport> report;
  InspectionColouring colouring;
  std::uint64_t revision = 0;  // bumps when the colouring changes (the painter re-uploads)
  double run_seconds = 0;

  // Export BCF / Report (WriteReport on a job), and what the last one wrote.
  bool exporting = false;
  std::string exporting_what;  // "BCF", "report"
  int export_done = 0, export_total = 0;
  std::string export_folder;   // <project>-report beside the project
  std::string export_message;  // "wrote ...", or the note / error
  std::string bcf_written;     // the .bcfzip the last export wrote; empty: none
};

// A BCF archive read back (File > Open, a drop): its topics listed, one chosen.
struct BcfView {
  std::string path;  // as opened
  bool opening = false;
  std::string opening_path;                   // the one being read
  std::shared_ptr<const BcfArchive> archive;  // null until one has opened
  int chosen = -1;                            // topic index; -1 = none
  std::string message;                        // what choosing it did, or why it could not
  std::string selected_guid;                  // the IfcGuid that selected an element
};

}  // namespace plumbline::app
