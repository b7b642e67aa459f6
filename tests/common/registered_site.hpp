// Test helper: a generated site registered with the real pipeline (its ground-truth clicks),
// planes fitted, opened as a SpatialDatabase, plus the as-built truth for checks. Header-only.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline::testing {

struct RegisteredSite {
  Site site;
  std::unique_ptr<SpatialDatabase> db;
  CadModel asbuilt;
  std::unique_ptr<RayCaster> asbuilt_scene;
};

inline std::unique_ptr<RegisteredSite> RegisterSite(const std::string& dir,
                                                    bool fit_planes = false) {
  auto out = std::make_unique<RegisteredSite>();
  auto site = LoadSite(dir);
  EXPECT_TRUE(site.ok()) << site.error().message;
  out->site = *site;
  auto map = ReadColmapText(site->map_colmap);
  auto cad = LoadCadModel(site->cad_model);
  EXPECT_TRUE(map.ok() && cad.ok());
  const RayCaster scene(*cad);
  ProjectData p;
  p.site_dir = site->dir.string();
  p.cad_model = site->cad_model.string();
  p.images_dir = site->images_dir.string();
  p.map = *map;
  // The simulator's map is right by construction: no keyframe check, as `eval paper` does.
  RegisterProjectOptions options;
  options.check_keyframes = false;
  options.fit_planes = fit_planes;
  const RegisterProjectReport r = RegisterProject(
      p, *cad, scene, *ReadClicksJson(site->ground_truth), site->images_dir, options);
  EXPECT_TRUE(r.success()) << r.registration.message;
  auto db = SpatialDatabase::FromData(std::move(p), std::move(*cad));
  EXPECT_TRUE(db.ok()) << db.error().message;
  out->db = std::move(*db);
  out->asbuilt = *LoadCadModel(site->asbuilt_model);
  out->asbuilt_scene = std::make_unique<RayCaster>(out->asbuilt);
  return out;
}

}  // namespace plumbline::testing
