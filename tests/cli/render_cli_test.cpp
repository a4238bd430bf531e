// The picture options of `gale run` and the `gale compare` command, end to end through the
// program: numbered frames, video through ffmpeg, strobe pictures, cameras, overlays, and the
// divergence report of compare.

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.h"

#include "gale/backends/registry.h"

namespace {

namespace fs = std::filesystem;

using Result = gale::testing::CliResult;

Result run(const std::string& args, const std::string& env = "") {
  return gale::testing::runCli(args, env);
}

std::string scene(const std::string& name) { return gale::testing::shippedScene(name); }

// A fresh, empty scratch directory in this build's tree.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(GALE_BINARY_DIR) / "tests" / "cli" / ("render_cli_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string firstBackend() { return gale::availableBackends().at(0); }

std::vector<unsigned char> readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Width and height of a PNG file from its IHDR chunk, or (0, 0) when it is not an 8-bit RGB PNG.
std::pair<int, int> pngSize(const fs::path& path) {
  const std::vector<unsigned char> b = readBytes(path);
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (b.size() < 33 || !std::equal(signature, signature + 8, b.begin()) ||
      std::string(b.begin() + 12, b.begin() + 16) != "IHDR" || b[24] != 8 || b[25] != 2) {
    return {0, 0};
  }
  const auto be32 = [&](std::size_t at) {
    return (b[at] << 24) | (b[at + 1] << 16) | (b[at + 2] << 8) | b[at + 3];
  };
  return {be32(16), be32(20)};
}

std::vector<std::string> listFiles(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string frameName(int k) {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", k);
  return name;
}

TEST(RunPictures, FramesWritesOneNumberedPngPerSampledInstant) {
  // 1 s at 10 frames per simulated second: frames at t = 0, 0.1, ..., 1.0, eleven of them.
  const fs::path dir = scratch("frames");
  const Result r = run("run " + scene("drag_only") + " --backend " + firstBackend() +
                       " --duration 1 --dt 0.01 --frames " + dir.string() +
                       " --fps 10 --width 96 --height 64 --supersample 1");
  ASSERT_EQ(r.status, 0) << r.output;
  std::vector<std::string> expected;
  for (int k = 0; k <= 10; ++k) expected.push_back(frameName(k));
  EXPECT_EQ(listFiles(dir), expected);
  for (const std::string& name : expected) {
    EXPECT_EQ(pngSize(dir / name), (std::pair{96, 64})) << name;
  }
  // The bodies move, and so do the frames.
  EXPECT_NE(readBytes(dir / frameName(0)), readBytes(dir / frameName(10)));

  // 0.5 s at 7 per second: t = 0, 1/7, ..., 3/7 (4/7 > 0.5): four frames.
  const fs::path dir7 = scratch("frames7");
  ASSERT_EQ(run("run " + scene("drag_only") + " --backend " + firstBackend() +
                " --duration 0.5 --frames " + dir7.string() +
                " --fps 7 --width 64 --height 48 --supersample 1")
                .status,
            0);
  EXPECT_EQ(listFiles(dir7).size(), 4u);
}

TEST(RunPictures, VideoNeedsFfmpegAndSaysSo) {
  const fs::path dir = scratch("novideo");
  const std::string video = (dir / "out.mp4").string();
  // With an empty PATH, ffmpeg cannot be found: a usage error naming it, and nothing runs.
  const Result r = run("run " + scene("drag_only") + " --backend " + firstBackend() +
                           " --duration 0.2 --video " + video,
                       "PATH=/nonexistent-gale-path");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("ffmpeg"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(video));
}

TEST(RunPictures, VideoIsEncodedThroughFfmpeg) {
  if (std::system("command -v ffmpeg >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "ffmpeg is not installed";
  }
  const fs::path dir = scratch("video");
  const fs::path video = dir / "out.mp4";
  // An odd size is padded to even for yuv420p.
  const Result r = run("run " + scene("drag_only") + " --backend " + firstBackend() +
                       " --duration 0.5 --video " + video.string() +
                       " --fps 20 --width 97 --height 64 --supersample 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::vector<unsigned char> b = readBytes(video);
  ASSERT_GT(b.size(), 100u);
  EXPECT_EQ(std::string(b.begin() + 4, b.begin() + 8), "ftyp");  // an MP4 container
}

TEST(RunPictures, StrobeCameraFollowAndOverlays) {
  const fs::path dir = scratch("strobe");
  const std::string base = "run " + scene("drag_only") + " --backend " + firstBackend() +
                           " --duration 1 --width 160 --height 90 --supersample 1";
  const fs::path strobe = dir / "strobe.png";
  ASSERT_EQ(run(base + " --strobe " + strobe.string() + " --strobe-count 5").status, 0);
  EXPECT_EQ(pngSize(strobe), (std::pair{160, 90}));

  const auto png = [&](const std::string& name, const std::string& flags) {
    const fs::path p = dir / name;
    const Result r = run(base + " --png " + p.string() + " " + flags);
    EXPECT_EQ(r.status, 0) << flags << ": " << r.output;
    EXPECT_EQ(pngSize(p), (std::pair{160, 90})) << flags;
    return readBytes(p);
  };
  const auto plain = png("plain.png", "--overlays none");
  const auto all = png("all.png", "");
  const auto camera = png("camera.png", "--overlays none --camera \"8,-30,6:8,0,2:50\"");
  const auto follow = png("follow.png", "--overlays none --follow Spinning");
  EXPECT_NE(plain, all);
  EXPECT_NE(plain, camera);
  EXPECT_NE(plain, follow);
  EXPECT_NE(camera, follow);
  // The same command gives the same bytes.
  EXPECT_EQ(all, png("again.png", ""));

  // A scene's Camera block frames the picture as --camera with the same values does.
  const fs::path withCamera = dir / "with_camera.scene";
  {
    std::ifstream in(scene("drag_only"), std::ios::binary);
    std::ofstream out(withCamera, std::ios::binary);
    out << in.rdbuf() << "\nCamera\nEye: (8, -30, 6)\nTarget: (8, 0, 2)\nFieldOfView: 50\n";
  }
  const fs::path fromBlock = dir / "camera_block.png";
  const Result rb = run("run " + withCamera.string() + " --backend " + firstBackend() +
                        " --duration 1 --width 160 --height 90 --supersample 1 --overlays none" +
                        " --png " + fromBlock.string());
  ASSERT_EQ(rb.status, 0) << rb.output;
  EXPECT_EQ(readBytes(fromBlock), camera);

  // Bad picture flags are usage errors.
  for (const std::string& bad :
       {std::string("--camera 1,2,3"), std::string("--camera \"1,2,3:1,2,3\""),
        std::string("--camera \"0,0,1:0,1,1:180\""), std::string("--follow Nobody"),
        std::string("--overlays text,sparkles"), std::string("--fps 0 --frames ") + dir.string(),
        std::string("--strobe-count 1 --strobe ") + strobe.string(),
        std::string("--force-scale -1")}) {
    const Result r = run(base + " --png " + (dir / "bad.png").string() + " " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.output;
  }
  EXPECT_NE(run(base + " --follow Nobody --png x.png").output.find("Spinning"), std::string::npos);
}

// Largest value of a column of compare's CSV, for rows of `body` (every body when empty).
double columnMax(const fs::path& csv, int column, const std::string& body = "") {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  double worst = -1.0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (cells.size() != 6) return -2.0;
    if (!body.empty() && cells[1] != body) continue;
    worst = std::max(worst, std::stod(cells[static_cast<std::size_t>(column)]));
  }
  return worst;
}

bool twoBackends() { return gale::availableBackends().size() >= 2; }

TEST(Compare, DragOnlySceneAgreesAcrossBackends) {
  if (!twoBackends()) GTEST_SKIP() << "needs two compiled backends";
  const auto names = gale::availableBackends();
  const fs::path dir = scratch("compare_drag");
  const fs::path csv = dir / "divergence.csv";
  const Result r = run("compare " + scene("drag_only") + " --backends " + names[0] + "," +
                       names[1] + " --duration 2 --csv " + csv.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,body,backend,reference,com_distance_m,orientation_deg");
  // 121 instants (t = 0 and 120 steps) x 3 bodies.
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 121u * 3u);
  const double worst = columnMax(csv, 4);
  EXPECT_GE(worst, 0.0);
  EXPECT_LT(worst, 1e-6) << r.output;
  // The report names every body and says the default 1 mm threshold was never passed.
  for (const std::string body : {"Thrown", "Light", "Spinning"}) {
    EXPECT_NE(r.output.find(body), std::string::npos) << r.output;
  }
  EXPECT_NE(r.output.find("never"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("kinetic " + names[1]), std::string::npos) << r.output;
  EXPECT_EQ(run("compare " + scene("drag_only") + " --backends " + names[0] + "," + names[1] +
                " --duration 2 --max-divergence 1e-6")
                .status,
            0);
}

TEST(Compare, MaxDivergenceFailsTheRunOnlyWhenExceeded) {
  if (!twoBackends()) GTEST_SKIP() << "needs two compiled backends";
  const auto names = gale::availableBackends();
  // The balls of sphere_drop reach the ground after about 2.5 s (the plain one) and 2.7 s:
  // 3 s covers both contacts, where the engines' contact models part ways.
  const std::string args = "compare " + scene("sphere_drop") + " --backends " + names[0] + "," +
                           names[1] + " --duration 3";
  const Result strict = run(args + " --max-divergence 1e-12");
  EXPECT_EQ(strict.status, 1) << strict.output;
  EXPECT_NE(strict.output.find("exceeds --max-divergence"), std::string::npos) << strict.output;
  const Result loose = run(args + " --max-divergence 10");
  EXPECT_EQ(loose.status, 0) << loose.output;
  EXPECT_EQ(loose.output.find("exceeds"), std::string::npos) << loose.output;
  // Without the flag the threshold only feeds the report: exit 0 however far apart.
  const Result report = run(args);
  EXPECT_EQ(report.status, 0) << report.output;
}

TEST(Compare, WritesSideBySidePictureAndChart) {
  if (!twoBackends()) GTEST_SKIP() << "needs two compiled backends";
  const auto names = gale::availableBackends();
  const fs::path dir = scratch("compare_pictures");
  const Result r = run("compare " + scene("chain") + " --backends " + names[0] + "," + names[1] +
                       " --duration 0.5 --width 200 --height 120 --png " +
                       (dir / "side.png").string() + " --chart " + (dir / "chart.png").string());
  ASSERT_EQ(r.status, 0) << r.output;
  const auto side = pngSize(dir / "side.png");
  EXPECT_EQ(side.first, 2 * 200 + 4);  // two panels and the gap between them
  EXPECT_GT(side.second, 120);         // plus the label bar
  EXPECT_EQ(pngSize(dir / "chart.png"), (std::pair{200, 120}));
}

TEST(Compare, UsageErrors) {
  const std::string b = firstBackend();
  EXPECT_EQ(run("compare " + scene("drag_only") + " --backends " + b).status, 2);
  EXPECT_EQ(run("compare " + scene("drag_only") + " --backends " + b + ",havok").status, 2);
  EXPECT_EQ(run("compare " + scene("drag_only") + " --backends " + b + "," + b + " --dt 0").status,
            2);
  EXPECT_EQ(run("compare " + scene("drag_only") + " --backends " + b + "," + b +
                " --max-divergence -1")
                .status,
            2);
  // One backend against itself agrees exactly.
  const Result same = run("compare " + scene("drag_only") + " --backends " + b + "," + b +
                          " --duration 0.5 --max-divergence 0");
  EXPECT_EQ(same.status, 0) << same.output;
}

}  // namespace
