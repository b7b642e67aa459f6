// The inspection report (issue 14): DIR/index.html, self-contained (its crops beside it in
// DIR/images, no network, sortable by deviation, prints on A4), and DIR/windows.csv with the same
// columns.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "plumbline/metric/inspect.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/report/findings.hpp"

namespace plumbline {

struct ReportSummary {
  std::string site;     // the project's name
  std::string created;  // xs:dateTime
  std::string author;
  std::string cad_model;  // file name
  const RegistrationRecord* registration = nullptr;
  // The registration's residuals as the engineer reads them ("map to model, RMS" -> "16.4 mm"),
  // from its stored report; empty when it has none.
  std::vector<std::pair<std::string, std::string>> residuals;
  int keyframes = 0, keyframes_excluded = 0;
};

// The CSV's header and rows (one per window of the inspection, in its order).
std::string WindowsCsv(const InspectionReport& inspection);

// Writes index.html, images/*.png (the crops of `findings`) and nothing else into `dir`
// (created). Each file is written atomically.
Status WriteHtmlReport(const std::filesystem::path& dir, const ReportSummary& summary,
                       const InspectionReport& inspection, const std::vector<Finding>& findings);

}  // namespace plumbline
