// The Controller's flights over time (issue 17 item 5): the timeline's choice of flight, every
// flight opened for "then and now", the window states of every flight on a Job (as `plumbline
// history` computes them), the model coloured by the chosen flight's states and its changes.
#include <cstdio>

#include "controller.hpp"
#include "flight_view.hpp"

namespace plumbline::app {
namespace {

// Every registered flight of the file, each its own database with that flight chosen, read as the
// file is now (an unregistered flight: none).
Result<std::vector<std::shared_ptr<const SpatialDatabase>>> OpenEveryFlight(
    const std::string& path, const std::vector<FlightSummary>& flights) {
  std::vector<std::shared_ptr<const SpatialDatabase>> out;
  for (const FlightSummary& f : flights) {
    if (!f.registered) {
      out.emplace_back();
      continue;
    }
    auto db = SpatialDatabase::Open(path, std::to_string(f.flight_id));
    if (!db) return db.error();
    out.push_back(std::shared_ptr<const SpatialDatabase>(std::move(*db)));
  }
  return out;
}

std::string FlightName(const FlightSummary& f) {
  return "flight " + std::to_string(f.flight_id) + (f.date.empty() ? "" : " (" + f.date + ")");
}

}  // namespace

void Controller::ResetFlights() {
  flight_dbs_job_.Cancel();
  states_job_.Cancel();
  switch_job_.Cancel();
  flight_thumbnail_job_.Cancel();
  flight_thumbnails_to_upload_.clear();
  keep_view_on_open_ = false;
  reselect_.clear();
  s_.flights = FlightsView{};
}

void Controller::AdoptFlights() {
  FlightsView& f = s_.flights;
  const ProjectData& p = s_.db->project();
  // Another flight of the same file (the timeline): what was opened and computed for the file
  // stays; anything else starts again.
  if (f.file_path != s_.project_path || f.file_revision != p.revision) {
    const double tolerance_m = f.tolerance_m;
    ResetFlights();
    f.file_path = s_.project_path;
    f.file_revision = p.revision;
    f.tolerance_m = tolerance_m;
  }
  f.flights = ListFlights(p);
  f.chosen = p.flight_id;
  f.switching = false;
  f.then_and_now.clear();
  RefreshFlightView();
  if (f.flight_dbs.empty() && !flight_dbs_job_.busy()) StartFlightDbs();
}

void Controller::StartFlightDbs() {
  FlightsView& f = s_.flights;
  if (f.flights.size() < 2) return;
  f.opening_flights = true;
  const std::string path = s_.project_path;
  const std::vector<FlightSummary> flights = f.flights;
  flight_dbs_job_.Start("opening every flight",
                        [path, flights] { return OpenEveryFlight(path, flights); });
}

void Controller::FlightsFileSaved(const std::string& revision) {
  // This window's save changed the measurements or the region, not the flights' maps or images:
  // the states stay; the flights are read again, so that a switch shows the file as saved.
  FlightsView& f = s_.flights;
  f.file_revision = revision;
  flight_dbs_job_.Cancel();
  f.flight_dbs.clear();
  f.opening_flights = false;
  StartFlightDbs();
}

void Controller::RefreshFlightView() {
  FlightsView& f = s_.flights;
  const int i = FlightIndex(f.states, f.chosen);
  f.colouring =
      i < 0 ? std::vector<WindowColour>{} : ColourStates(s_.db->cad(), f.states[i].states);
  f.changes = ChangesAtFlight(f.states, f.chosen, f.tolerance_m);
  ++f.revision;
}

void Controller::ChooseFlight(const std::string& selector) {
  if (!s_.db) return ReportError("flight: no project is open");
  FlightsView& f = s_.flights;
  const Result<std::int64_t> id = FindFlight(f.flights, selector);
  if (!id) return ReportError("flight: " + id.error().message);
  if (*id == f.chosen) return;
  if (s_.mode == Mode::kRegister || s_.opening || s_.wizard.saving || f.switching)
    return ReportError("flight: finish what is running first (registering, opening, saving)");
  for (const FlightSummary& summary : f.flights)
    if (summary.flight_id == *id && !summary.registered)
      return ReportError("flight: " + FlightName(summary) + " is not registered");
  // The measurements are the chosen flight's: a switch would lose those not saved.
  if (std::string why = UnsavedWork("flight " + selector); !why.empty()) return ReportError(why);
  f.switching = true;
  keep_view_on_open_ = true;
  reselect_ = s_.has_selection ? s_.selection.element_name : "";
  s_.status = "opening flight " + selector + " ...";
  // An opened flight's database is taken as it is; the model mesh is the same model's.
  std::shared_ptr<const SpatialDatabase> db;
  for (std::size_t i = 0; i < f.flights.size() && i < f.flight_dbs.size(); ++i)
    if (f.flights[i].flight_id == *id) db = f.flight_dbs[i];
  const std::string path = s_.project_path, flight = std::to_string(*id);
  switch_job_.Start("opening flight " + flight, [db, path, flight]() -> Result<OpenedProject> {
    if (!db) return OpenProjectFile(path, flight);
    OpenedProject opened;
    opened.db = db;
    opened.mesh = BuildModelMesh(db->cad());
    opened.path = path;
    return opened;
  });
}

void Controller::ComputeWindowStates() {
  if (!s_.db) return ReportError("window states: no project is open");
  FlightsView& f = s_.flights;
  if (f.states_running) return;
  f.states_running = true;
  f.states_done = 0;
  f.states_total = static_cast<int>(f.flights.size());
  states_progress_ = std::make_shared<JobProgress>();
  auto progress = states_progress_;
  s_.status = "window states of every flight ...";
  const std::string path = s_.project_path;
  auto db = s_.db;
  states_job_.Start("window states", [path, db, progress] {
    return StatesOfEveryFlight(path, db->project(),
                               [progress](const FlightSummary& f, int done, int total) {
                                 progress->Set(FlightName(f), done, total);
                               });
  });
}

void Controller::ChooseChange(std::size_t index) {
  const FlightsView& f = s_.flights;
  if (!s_.db || index >= f.changes.size())
    return ReportError("change: the chosen flight lists " + std::to_string(f.changes.size()) +
                       " changes");
  const WindowChange change = f.changes[index];
  std::optional<std::size_t> e = s_.db->cad().FindElement(change.element);
  if (!e && !change.guid.empty()) e = s_.db->cad().FindElement(change.guid);
  if (!e) return ReportError("change: the model has no element " + change.element);
  ChooseElement(static_cast<int>(*e));
  // Its best photo in this flight, which shows the change.
  if (const int k = s_.KeyframeIndex(change.keyframe); k >= 0) ShowKeyframe(k);
}

void Controller::StartThenAndNow() {
  FlightsView& f = s_.flights;
  f.then_and_now.clear();
  flight_thumbnail_job_.Cancel();
  flight_thumbnails_to_upload_.clear();
  if (!s_.has_selection || f.flight_dbs.size() != f.flights.size() || f.flights.size() < 2) return;
  QueryOptions options;
  options.top_k = 1;
  std::vector<std::filesystem::path> paths;
  const int si = s_.selection.element;
  for (std::size_t i = 0; i < f.flights.size(); ++i) {
    FlightThumbnail t;
    t.flight_id = f.flights[i].flight_id;
    t.date = f.flights[i].date;
    const std::shared_ptr<const SpatialDatabase>& db = f.flight_dbs[i];
    if (db && si >= 0) {
      const std::vector<RankedView> views = RankViews(*db, si, options);
      if (!views.empty()) {
        t.keyframe = views[0].keyframe;
        t.whole = views[0].whole;
        t.pixels_per_metre = views[0].pixels_per_metre;
        if (const Keyframe* k = db->project().map.FindKeyframe(t.keyframe))
          t.image = db->ImagePath(static_cast<std::size_t>(k - db->project().map.keyframes.data()))
                        .string();
      }
    }
    if (const int fi = FlightIndex(f.states, t.flight_id); fi >= 0)
      for (const WindowState& w : f.states[fi].states)
        if (w.element == s_.selection.element_name) t.state = w.state;
    if (t.image.empty()) t.error = "no keyframe of this flight shows it";
    paths.emplace_back(t.image);
    f.then_and_now.push_back(std::move(t));
  }
  flight_thumbnail_job_.Start("loading then and now", [paths]() -> Result<ThumbnailImages> {
    ThumbnailImages out;
    for (const std::filesystem::path& p : paths) {
      Result<RgbaImage> image =
          p.empty() ? Result<RgbaImage>(Error{"no view"}) : LoadThumbnail(p, 160);
      out.errors.push_back(image.ok() ? "" : image.error().message);
      out.images.push_back(image.ok() ? std::optional<RgbaImage>(std::move(*image)) : std::nullopt);
    }
    return out;
  });
}

void Controller::PollFlights() {
  FlightsView& f = s_.flights;
  if (auto r = flight_dbs_job_.Poll()) {
    f.opening_flights = false;
    if (r->ok()) {
      f.flight_dbs = std::move(r->value());
      StartThenAndNow();  // a window selected while they opened
    } else {
      ReportError("flights: " + r->error().message);
    }
  }
  if (states_job_.busy() && states_progress_) {
    std::string stage;
    states_progress_->Get(&stage, &f.states_done, &f.states_total);
  }
  if (auto r = states_job_.Poll()) {
    f.states_running = false;
    if (r->ok()) {
      f.states = std::move(r->value());
      RefreshFlightView();
      s_.layers.states = true;  // what was asked for is shown
      StartThenAndNow();        // with each flight's state
      char text[160];
      std::snprintf(text, sizeof(text), "window states of %zu flights in %.1f s: %zu changes at %s",
                    f.states.size(), states_job_.seconds(), f.changes.size(),
                    f.chosen_date().c_str());
      s_.status = text;
    } else {
      ReportError("window states: " + r->error().message);
    }
  }
  if (auto r = switch_job_.Poll()) {
    f.switching = false;
    if (r->ok()) {
      Adopt(std::move(r->value()));
    } else {
      keep_view_on_open_ = false;
      ReportError("flight: " + r->error().message);
    }
  }
  if (auto r = flight_thumbnail_job_.Poll(); r && r->ok()) {
    ThumbnailImages& t = r->value();
    for (std::size_t i = 0; i < t.images.size() && i < f.then_and_now.size(); ++i) {
      if (t.images[i]) {
        f.then_and_now[i].ready = true;
        f.then_and_now[i].width = t.images[i]->width;
        f.then_and_now[i].height = t.images[i]->height;
        flight_thumbnails_to_upload_.emplace_back(static_cast<int>(i), std::move(*t.images[i]));
      } else if (f.then_and_now[i].error.empty()) {
        f.then_and_now[i].error = t.errors[i];
      }
    }
  }
}

bool Controller::FlightsIdle() const {
  return !flight_dbs_job_.busy() && !states_job_.busy() && !switch_job_.busy() &&
         !flight_thumbnail_job_.busy() && flight_thumbnails_to_upload_.empty();
}

std::vector<std::pair<int, RgbaImage>> Controller::TakeFlightThumbnails() {
  return std::exchange(flight_thumbnails_to_upload_, {});
}

}  // namespace plumbline::app
