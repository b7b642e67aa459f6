#include "plumbline/report/html_report.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "plumbline/util/files.hpp"

namespace plumbline {
namespace fs = std::filesystem;
namespace {

std::string Html(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string Fixed(double value, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

std::string Csv(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// What the table and the CSV show beyond the inspection's own fields.
std::string StatusText(const WindowInspection& w) {
  return !w.measured ? "not measured" : w.flagged ? "flagged" : "within tolerance";
}
std::string ImageName(const WindowInspection& w) {  // the folder is the project's images
  return fs::path(w.image).filename().string();
}
double Worst(const WindowInspection& w) {
  return std::max(std::abs(w.deviation_width_m), std::abs(w.deviation_height_m));
}

const char kStyle[] = R"(
body{font:13px/1.4 "DejaVu Sans",Arial,sans-serif;margin:24px;color:#222}
h1{font-size:20px;margin:0 0 4px}
.meta{color:#555;margin-bottom:12px}
.summary{display:flex;gap:12px;flex-wrap:wrap;margin:12px 0}
.summary div{border:1px solid #ccc;border-radius:4px;padding:6px 10px}
.summary b{display:block;font-size:18px}
table{border-collapse:collapse;width:100%}
th,td{border-bottom:1px solid #ddd;padding:4px 6px;text-align:left;vertical-align:middle}
th{background:#f2f2f2;cursor:pointer;user-select:none}
td.n{text-align:right;font-variant-numeric:tabular-nums}
tr.flagged td{background:#fde8e8}
tr.notmeasured td{color:#777}
img.crop{max-width:180px;max-height:120px}
@page{size:A4 landscape;margin:12mm}
@media print{body{margin:0}th{cursor:auto}tr{break-inside:avoid}img.crop{max-width:140px}}
)";

// Sorting by a column's data-key (numbers where it has them); no network, no library.
const char kScript[] = R"(
document.querySelectorAll('th[data-col]').forEach(function(th){
  th.addEventListener('click',function(){
    var col=+th.dataset.col, body=document.querySelector('tbody');
    var asc=th.dataset.asc!=='1'; th.dataset.asc=asc?'1':'0';
    var rows=Array.prototype.slice.call(body.rows);
    rows.sort(function(a,b){
      var x=a.cells[col].dataset.key, y=b.cells[col].dataset.key;
      var nx=parseFloat(x), ny=parseFloat(y);
      var c=(!isNaN(nx)&&!isNaN(ny))?nx-ny:String(x).localeCompare(String(y));
      return asc?c:-c;});
    rows.forEach(function(r){body.appendChild(r);});
  });
});
)";

std::string Cell(const std::string& text, const std::string& key, bool number = false) {
  return std::string("<td") + (number ? " class=\"n\"" : "") + " data-key=\"" + Html(key) + "\">" +
         text + "</td>";
}

std::string SummaryHtml(const ReportSummary& s, const InspectionReport& inspection) {
  const int windows = static_cast<int>(inspection.windows.size());
  std::ostringstream out;
  auto box = [&out](const std::string& value, const std::string& label) {
    out << "<div><b>" << value << "</b>" << label << "</div>";
  };
  out << "<div class=\"summary\">";
  box(std::to_string(windows), "windows in the model");
  box(std::to_string(inspection.measured), "measured");
  box(std::to_string(inspection.flagged),
      "flagged (beyond " + Fixed(inspection.tolerance_m * 100, 1) + " cm)");
  box(std::to_string(windows - inspection.measured), "not measured (not seen whole)");
  if (s.registration) {
    const RegistrationRecord& g = *s.registration;
    box(Html(g.method), "registration");
    box(Fixed(g.translation_sigma_m * 1000, 1) + " mm", "translation &sigma;");
    box(Fixed(g.rotation_sigma_deg, 3) + "&deg;", "rotation &sigma;");
    box(Fixed(g.scale_sigma_rel * 1e6, 0) + " ppm", "scale &sigma;");
  }
  for (const auto& [label, value] : s.residuals) box(Html(value), Html(label));
  box(std::to_string(s.keyframes - s.keyframes_excluded) + " / " + std::to_string(s.keyframes),
      "keyframes agreeing with the model");
  out << "</div>";
  return out.str();
}

std::string RowHtml(const WindowInspection& r, const Finding* f, const std::string& crop) {
  std::ostringstream out;
  out << "<tr class=\"" << (r.flagged ? "flagged" : r.measured ? "" : "notmeasured") << "\">";
  out << Cell(crop.empty() ? "" : "<img class=\"crop\" src=\"" + Html(crop) + "\" alt=\"\">", "");
  const std::string name = f ? f->display_name : DisplayName(r.element);
  out << Cell(Html(name) + "<br><small>" + Html(r.guid) + "</small>", name);
  out << Cell(Fixed(r.design_width_m, 3) + " &times; " + Fixed(r.design_height_m, 3),
              Fixed(r.design_width_m, 4), true);
  if (r.measured) {
    out << Cell(Fixed(r.measured_width_m, 3) + " &times; " + Fixed(r.measured_height_m, 3),
                Fixed(r.measured_width_m, 4), true);
    out << Cell(
        Fixed(r.deviation_width_m * 100, 1) + " &plusmn; " + Fixed(r.sigma_width_m * 100, 1),
        Fixed(r.deviation_width_m, 5), true);
    out << Cell(
        Fixed(r.deviation_height_m * 100, 1) + " &plusmn; " + Fixed(r.sigma_height_m * 100, 1),
        Fixed(r.deviation_height_m, 5), true);
    out << Cell(Fixed(Worst(r) * 100, 1), Fixed(Worst(r), 5), true);
    out << Cell(std::to_string(r.keyframe) + "<br><small>" + Html(ImageName(r)) + "</small>",
                std::to_string(r.keyframe));
  } else {
    for (int i = 0; i < 4; ++i) out << Cell("&ndash;", "", true);
    out << Cell("", "");
  }
  out << Cell(Html(StatusText(r)) + (r.measured ? "" : "<br><small>" + Html(r.reason) + "</small>"),
              StatusText(r));
  out << "</tr>\n";
  return out.str();
}

}  // namespace

std::string WindowsCsv(const InspectionReport& inspection) {
  std::ostringstream csv;
  csv << "element,guid,status,design_width_m,design_height_m,measured_width_m,measured_height_m,"
         "deviation_width_m,sigma_width_m,deviation_height_m,sigma_height_m,keyframe,image,"
         "reason\n";
  for (const WindowInspection& w : inspection.windows) {
    const WindowInspection& r = w;
    csv << Csv(r.element) << ',' << r.guid << ',' << StatusText(r) << ','
        << Fixed(r.design_width_m, 4) << ',' << Fixed(r.design_height_m, 4) << ',';
    if (r.measured)
      csv << Fixed(r.measured_width_m, 4) << ',' << Fixed(r.measured_height_m, 4) << ','
          << Fixed(r.deviation_width_m, 4) << ',' << Fixed(r.sigma_width_m, 4) << ','
          << Fixed(r.deviation_height_m, 4) << ',' << Fixed(r.sigma_height_m, 4) << ','
          << r.keyframe << ',' << Csv(ImageName(r)) << ',';
    else
      csv << ",,,,,,,,";
    csv << Csv(r.reason) << '\n';
  }
  return csv.str();
}

Status WriteHtmlReport(const fs::path& dir, const ReportSummary& s,
                       const InspectionReport& inspection, const std::vector<Finding>& findings) {
  std::error_code ec;
  fs::create_directories(dir / "images", ec);
  if (ec)
    return Error{"cannot create the report folder " + (dir / "images").string() + ": " +
                 ec.message()};
  std::map<const WindowInspection*, const Finding*> by_window;
  for (const Finding& f : findings) by_window[f.window] = &f;
  std::ostringstream rows;
  int index = 0;
  for (const WindowInspection& w : inspection.windows) {
    const auto it = by_window.find(&w);
    const Finding* f = it == by_window.end() ? nullptr : it->second;
    std::string crop;
    if (f && !f->crop_png.empty()) {
      crop = "images/window-" + std::to_string(index) + ".png";
      if (Status st =
              WriteFileAtomic(dir / crop, std::string(f->crop_png.begin(), f->crop_png.end()));
          !st)
        return st;
    }
    rows << RowHtml(w, f, crop);
    ++index;
  }
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>"
       << Html(s.site) << " &ndash; as-built inspection</title>\n<style>" << kStyle
       << "</style></head><body>\n<h1>" << Html(s.site) << ": as-built window inspection</h1>\n"
       << "<div class=\"meta\">Model " << Html(s.cad_model) << " &middot; " << Html(s.created)
       << " &middot; by " << Html(s.author) << " &middot; made with plumbline</div>\n"
       << SummaryHtml(s, inspection)
       << "<table><thead><tr><th>Best view</th><th data-col=\"1\">Window</th>"
          "<th data-col=\"2\">Design W &times; H (m)</th><th data-col=\"3\">Measured W &times; H "
          "(m)</th>"
          "<th data-col=\"4\">&Delta; width (cm)</th><th data-col=\"5\">&Delta; height (cm)</th>"
          "<th data-col=\"6\">|&Delta;| max (cm)</th><th data-col=\"7\">Keyframe</th>"
          "<th data-col=\"8\">Status</th></tr></thead>\n<tbody>\n"
       << rows.str() << "</tbody></table>\n<script>" << kScript << "</script>\n</body></html>\n";
  return WriteFileAtomic(dir / "index.html", html.str());
}

}  // namespace plumbline
