// Window openings in the textured walls (TextureOptions::window_openings). A planar wall shows a
// window's frame reveals and recessed glass where the keyframe that textured them saw them; a novel
// view sees them elsewhere (on the paper site the reveals scored 11.5 dB, docs/texture.md). The CAD
// gives each window's section (frame widths, glass depth); where the window actually stands, as
// built, is read off the wall's own orthophoto: the frame's outer edges. Private to src/texture/.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "plumbline/texture/texture.hpp"

namespace plumbline::texture_detail {

struct WindowOpening {
  int element = -1;             // the CAD window (index into CadModel::elements)
  Eigen::AlignedBox2d outline;  // the frame's outer edges as built, found in the host's texture
                                // (host plane frame: x right, y down, metres)
  Eigen::AlignedBox2d hole;     // inside the frame: the outline less the CAD's frame widths
  double depth_m = 0;           // the glass behind the wall plane (the CAD's)
};

// The CAD windows (type IfcWindow) among host.elements, each located in the host's texture (bgr and
// mask as PlaneTexture: texel (i, j) centred on ((i + 0.5) s, (j + 0.5) s)). A window that cannot
// be opened (no face flush with the wall, no glass face behind it, its frame not found in the
// texture) gets a line in `messages` and stays part of the wall. `considered` counts the windows.
std::vector<WindowOpening> FindWindowOpenings(const CadModel& cad, const TexturePlane& host,
                                              const cv::Mat& bgr, const cv::Mat& mask,
                                              const TextureOptions& options, int* considered,
                                              std::vector<std::string>* messages);

// Where the ray from a camera centre to a point inside an opening enters the host plane (host
// plane frame, metres), when it does so inside `through.rect` grown by `slack_m`; nullopt when
// the camera is not on the wall's outer side, the point is in front of the wall, or the ray
// enters outside the opening (it would pass through the frame or the wall). Pure geometry: the
// caller still tests the CAD for occluders in front of the wall, up to the entry point.
std::optional<Eigen::Vector2d> EntryThroughOpening(const TexturePlane::SeenThrough& through,
                                                   const Rigid3d& host_from_cad,
                                                   const Eigen::Vector3d& centre_in_cad,
                                                   const Eigen::Vector3d& p_in_cad, double slack_m);

// The opening's glass and its left, right, top and bottom reveals (in that order) as charts seen
// through the opening (TexturePlane::through), named window_<n>_<part>, each with its candidate
// keyframes (possibly none: a sill no keyframe looks at is still part of the box).
std::vector<TexturePlane> OpeningCharts(const SpatialDatabase& db, const TexturePlane& host,
                                        const WindowOpening& o, int n,
                                        int frustum_samples_per_side);

}  // namespace plumbline::texture_detail
