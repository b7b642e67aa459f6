// Issue 14's acceptance figure on the paper preset (the site the ctest fixture paper_site
// generates): each written BCF camera, read back from the .bcfzip, puts the window's true as-built
// corners (ground truth, CAD frame, taken to IFC coordinates) within 2 px RMS of where the true
// keyframe pose puts them in the undistorted snapshot.
#include <gtest/gtest.h>

#include "../common/registered_site.hpp"
#include "plumbline/eval/bcf_truth.hpp"
#include "plumbline/report/report.hpp"

namespace plumbline {
namespace {

TEST(PaperSiteBcf, CamerasAreThePhotosCamerasWithinTwoPixels) {
  const auto site = testing::RegisterSite(PAPER_SITE, /*fit_planes=*/true);
  const InspectionReport inspection = InspectWindows(*site->db, InspectOptions{});
  ASSERT_TRUE(inspection.ok) << inspection.error;
  EXPECT_GE(inspection.flagged, 15);  // the paper's 15 south windows, and more
  for (BcfVersion version : {BcfVersion::k2_1, BcfVersion::k3_0}) {
    const std::filesystem::path out =
        std::filesystem::temp_directory_path() /
        (std::string("plumbline_paper_bcf_") + BcfVersionName(version));
    std::filesystem::remove_all(out);
    ReportOptions o;
    o.site_name = "paper";
    o.html = o.csv = false;
    o.findings.snapshot.version = version;
    const ReportResult r = WriteReport(*site->db, inspection, "paper.plumbline", out, o);
    ASSERT_TRUE(r.ok) << r.error;
    const Result<BcfArchive> written = ReadBcf(r.bcf);
    ASSERT_TRUE(written.ok()) << written.error().message;
    const BcfCameraTruth c =
        CheckBcfAgainstTruth(*written, inspection, *site->db, site->site, o.findings.snapshot);
    std::printf("BCF %s on the paper preset: %d topics, %d corners, RMS %.3f px, max %.3f px\n",
                BcfVersionName(version), c.topics, c.corners, c.rms_px, c.max_px);
    EXPECT_TRUE(c.problems.empty()) << c.problems.front();
    EXPECT_EQ(c.topics, inspection.flagged);
    EXPECT_EQ(c.corners, 4 * c.topics);
    EXPECT_LT(c.rms_px, 2.0);
  }
}

}  // namespace
}  // namespace plumbline
