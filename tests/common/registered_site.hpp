// Test helper: a generated site registered with the real pipeline (its ground-truth clicks),
// planes fitted, opened as a SpatialDatabase, plus the as-built truth for checks. Header-only.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/spatial/project_planes.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/inputs/site.hpp"

namespace plumbline::testing {

struct RegisteredSite {
  Site site;
  std::unique_ptr<SpatialDatabase> db;
  CadModel asbuilt;
  std::unique_ptr<RayCaster> asbuilt_scene;
};

inline std::unique_ptr<RegisteredSite> RegisterSite(const std::string& dir, bool fit_planes = false) {
  auto out = std::make_unique<RegisteredSite>();
  auto site = LoadSite(dir);
  EXPECT_TRUE(site.ok()) << site.error().message;
  out->site = *site;
  auto map = ReadColmapText(site->map_colmap);
  auto cad = LoadCadModel(site->cad_model);
  EXPECT_TRUE(map.ok() && cad.ok());
  const RayCaster scene(*cad);
  RegistrationInput in;
  in.map = &*map;
  in.cad = &scene;
  in.images_dir = site->images_dir;
  in.clicks = *ReadClicksJson(site->ground_truth);
  const RegistrationReport r = RegisterMap(in);
  EXPECT_TRUE(r.success) << r.message;
  // The uncertainty keys the measurement reads, as `plumbline register` writes them.
  const std::string uncertainty =
      "{\"uncertainty\": {\"scale_sigma_rel\": " + std::to_string(r.refine.scale_sigma_rel) +
      ", \"translation_sigma_m\": " + std::to_string(r.refine.translation_sigma_m) + "}}";
  ProjectData p = MakeRegisteredProject(*map, {r.method, r.cad_from_map, uncertainty}, site->dir.string(),
                                        site->cad_model.string(), site->images_dir.string());
  if (fit_planes) FitProjectPlanes(&p);
  auto db = SpatialDatabase::FromData(std::move(p), std::move(*cad));
  EXPECT_TRUE(db.ok()) << db.error().message;
  out->db = std::move(*db);
  out->asbuilt = *LoadCadModel(site->asbuilt_model);
  out->asbuilt_scene = std::make_unique<RayCaster>(out->asbuilt);
  return out;
}

}  // namespace plumbline::testing
