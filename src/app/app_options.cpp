#include "app_options.hpp"

#include <cstdio>

namespace plumbline::app {

const char* AppUsage() {
  return "usage: plumbline-app [PROJECT] [--script FILE] [--screenshot PATH] [--dump-state PATH]\n"
         "                     [--size WxH] [--no-vsync] [--register SITE_DIR] [--point-budget N]\n"
         "                     [--full-resolution]\n"
         "  PROJECT          a project: registered, it opens for inspection; made by plumbline "
         "new\n"
         "                   (or File > New project) and not registered, in the registration "
         "wizard\n"
         "  --register SITE  open a site folder in the registration wizard instead\n"
         "  --script FILE    play input events from FILE (docs/workstation.md)\n"
         "  --screenshot P   save the last frame as a PNG at the end\n"
         "  --dump-state P   write the app state as JSON at the end\n"
         "  --size WxH       window size in screen pixels (default 1600x1000)\n"
         "  --no-vsync       do not wait for the display between frames (frame-time runs)\n"
         "  --point-budget N map points drawn at most, an even subsample (default 100000; 0: all)\n"
         "  --full-resolution  draw the 3D view at full resolution while it moves too (default:\n"
         "                   half resolution while the camera moves, full when it stops)\n"
         "Without --script, --screenshot or --dump-state make the app wait until the project is\n"
         "open and everything is drawn, write them and exit.\n";
}

Result<AppOptions> ParseAppOptions(const std::vector<std::string>& args) {
  AppOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&](std::string* out) -> bool {
      if (i + 1 >= args.size()) return false;
      *out = args[++i];
      return true;
    };
    if (a == "-h" || a == "--help") {
      o.help = true;
    } else if (a == "--script") {
      if (!value(&o.script)) return Error{"--script needs a file"};
    } else if (a == "--screenshot") {
      if (!value(&o.screenshot)) return Error{"--screenshot needs a path"};
    } else if (a == "--dump-state") {
      if (!value(&o.dump_state)) return Error{"--dump-state needs a path"};
    } else if (a == "--register") {
      if (!value(&o.register_site)) return Error{"--register needs a site folder"};
    } else if (a == "--no-vsync") {
      o.vsync = false;
    } else if (a == "--full-resolution") {
      o.full_resolution = true;
    } else if (a == "--point-budget") {
      std::string n;
      int budget = -1;
      char extra = 0;
      if (!value(&n) || std::sscanf(n.c_str(), "%d%c", &budget, &extra) != 1 || budget < 0)
        return Error{"--point-budget needs a number of points >= 0 (0: all)"};
      o.point_budget = budget;
    } else if (a == "--size") {
      std::string size;
      if (!value(&size)) return Error{"--size needs WxH, e.g. 1600x1000"};
      int w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(size.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || x != 'x' || w < 320 ||
          h < 240 || w > 16384 || h > 16384)
        return Error{"--size '" + size + "': expected WxH with W >= 320 and H >= 240"};
      o.width = w;
      o.height = h;
    } else if (!a.empty() && a[0] == '-') {
      return Error{"unknown option '" + a + "'"};
    } else if (o.project.empty()) {
      o.project = a;
    } else {
      return Error{"more than one project given ('" + o.project + "' and '" + a + "')"};
    }
  }
  if (!o.project.empty() && !o.register_site.empty())
    return Error{"give a PROJECT or --register SITE, not both"};
  return o;
}

}  // namespace plumbline::app
