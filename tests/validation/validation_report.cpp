// gale_validation_report: runs every validation case (tests/validation/cases.h) on every compiled
// backend and writes the tables "case | expected | ODE | Bullet | error" as Markdown, and one
// plot per case as PNG. The same functions back the GoogleTest checks, so the numbers printed
// are the numbers tested.
//
//   gale_validation_report [--markdown FILE] [--splice FILE] [--images DIR]
//
// --markdown writes the tables to FILE ('-' or nothing: standard output). --splice replaces the
// text between the lines "<!-- validation-report:begin -->" and "<!-- validation-report:end -->"
// of FILE with them. --images writes DIR/validation-<case>.png. Exit status 1 when a check fails.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cases.h"
#include "contact_agreement.h"
#include "gale/backends/registry.h"
#if GALE_HAVE_RENDER
#include "gale/render/canvas.h"
#endif

namespace {

using namespace gale;
using namespace gale::validation;

std::string num(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.7g", v);
  return buffer;
}

std::string sci(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2e", v);
  return buffer;
}

// A Markdown table cell: pipes escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '|') out += '\\';
    out += c;
  }
  return out;
}

std::string backendTitle(const std::string& name) {
  if (name == "ode") return "ODE";
  if (name == "bullet") return "Bullet";
  return name;
}

#if GALE_HAVE_RENDER
Vec3 backendColor(std::size_t i) {
  static const Vec3 colors[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                {0.58, 0.40, 0.74}};
  return colors[i % 4];
}

void plot(const Case& c, const std::vector<Outcome>& runs,
          const std::string& path) {
  render::Chart chart;
  chart.title = c.title;
  chart.xLabel = c.xLabel;
  chart.yLabel = c.yLabel;
  // References once (from the first run), as wide light-grey bands under the runs.
  for (const Curve& curve : runs.front().curves) {
    if (!curve.reference) continue;
    render::ChartSeries s;
    s.label = curve.label;
    s.color = Vec3(0.55, 0.55, 0.55);
    s.width = 6.0;
    s.points = curve.points;
    chart.series.push_back(s);
  }
  static const render::DashStyle dashes[] = {render::DashStyle::Solid, render::DashStyle::Dashed,
                                             render::DashStyle::Dotted, render::DashStyle::DashDot};
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::size_t k = 0;
    for (const Curve& curve : runs[i].curves) {
      if (curve.reference) continue;
      render::ChartSeries s;
      s.label = curve.label;
      s.color = c.engineFree ? backendColor(k) : backendColor(i);
      s.dash = c.engineFree ? render::DashStyle::Solid : dashes[(i + k) % 4];
      s.width = 2.0;
      s.points = curve.points;
      chart.series.push_back(s);
      ++k;
    }
  }
  render::writePng(render::drawChart(chart, 900, 520), path);
}
#endif

void caseSection(std::ostream& md, const Case& c, const std::vector<std::string>& names,
                 const std::vector<Outcome>& runs, bool havePlot, bool& allPassed) {
  md << "### " << c.title << "\n\n";
  md << "Case `" << c.id << "`, asserted by `" << c.test << "`. Reference: " << c.reference
     << ". Tolerance: " << c.tolerance << ".\n\n";
  if (c.engineFree) {
    md << "| quantity | expected | gale (core) | error | tolerance | |\n"
          "|---|---|---|---|---|---|\n";
    for (const Check& k : runs.front().checks) {
      allPassed = allPassed && k.passed();
      md << "| " << cell(k.quantity) << " | " << num(k.expected) << " | " << num(k.measured)
         << " | " << sci(k.error()) << " | " << sci(k.tolerance) << " | "
         << (k.passed() ? "pass" : "FAIL")
         << " |\n";
    }
  } else {
    md << "| quantity | expected";
    for (const std::string& n : names) md << " | " << backendTitle(n);
    md << " | largest error | tolerance | |\n|---|---";
    for (std::size_t i = 0; i < names.size(); ++i) md << "|---";
    md << "|---|---|---|\n";
    const std::size_t rows = runs.front().checks.size();
    for (std::size_t r = 0; r < rows; ++r) {
      const Check& first = runs.front().checks[r];
      md << "| " << cell(first.quantity) << " | " << num(first.expected);
      double worst = 0.0;
      bool passed = true;
      for (const Outcome& o : runs) {
        const Check& k = o.checks[r];
        md << " | " << num(k.measured);
        worst = std::max(worst, std::isfinite(k.error()) ? std::abs(k.error()) : INFINITY);
        passed = passed && k.passed();
      }
      allPassed = allPassed && passed;
      md << " | " << sci(worst) << " | " << sci(first.tolerance) << " | "
         << (passed ? "pass" : "FAIL") << " |\n";
    }
  }
  md << "\n";
  if (havePlot) md << "![" << c.id << "](images/validation-" << c.id << ".png)\n\n";
}

void agreementSection(std::ostream& md, const std::string& a, const std::string& b,
                      bool& allPassed) {
  md << "### Contact scenes: " << backendTitle(a) << " against " << backendTitle(b) << "\n\n";
  md << "Aggregate measures of `tests/backends/contact_agreement_test.cpp`; the tolerances and "
        "their reasons are in the section \"Contact scenes: aggregate agreement\" above.\n\n";
  md << "| scene | quantity | " << backendTitle(a) << " | " << backendTitle(b)
     << " | difference | tolerance | |\n|---|---|---|---|---|---|---|\n";
  for (const AgreementScene& s : agreementScenes()) {
    for (const Agreement& g : contactAgreement(s, a, b)) {
      allPassed = allPassed && g.passed();
      md << "| " << s.name << " | " << cell(g.quantity) << " | " << num(g.a) << " | " << num(g.b)
         << " | " << sci(g.b - g.a) << " | " << sci(g.tolerance) << " | "
         << (g.passed() ? "pass" : "FAIL") << " |\n";
    }
  }
  md << "\n";
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::string markdown, splice, images;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--markdown" || arg == "--splice" || arg == "--images") && i + 1 < argc) {
      (arg == "--markdown" ? markdown : arg == "--splice" ? splice : images) = argv[++i];
    } else {
      std::cerr << "usage: gale_validation_report [--markdown FILE] [--splice FILE] "
                   "[--images DIR]\n";
      return 2;
    }
  }
#if !GALE_HAVE_RENDER
  if (!images.empty()) {
    std::cerr << "gale_validation_report: --images needs the renderer, not in this build\n";
    return 2;
  }
#endif
  try {
    const std::vector<std::string> names = availableBackends();
    std::ostringstream md;
    md << "Generated by `scripts/validation-report` (gale_validation_report) on the compiled "
          "backends:";
    for (std::size_t i = 0; i < names.size(); ++i) md << (i ? ", " : " ") << backendTitle(names[i]);
    md << ". Error = gale - expected; \"largest error\" is over the backends.\n\n";
    bool allPassed = true;
    for (const Case& c : allCases()) {
      std::cerr << "case " << c.id << '\n';
      std::vector<Outcome> runs;
      std::vector<std::string> ran;
      if (c.engineFree) {
        runs.push_back(c.run(""));
        ran.push_back("core");
      } else {
        for (const std::string& n : names) {
          runs.push_back(c.run(n));
          ran.push_back(n);
        }
      }
      bool havePlot = false;
#if GALE_HAVE_RENDER
      if (!images.empty() && !c.xLabel.empty() && !runs.empty()) {
        plot(c, runs, images + "/validation-" + c.id + ".png");
        havePlot = true;
      }
#endif
      caseSection(md, c, ran, runs, havePlot, allPassed);
    }
    if (names.size() >= 2) agreementSection(md, names[0], names[1], allPassed);
    if (!allPassed) md << "**Some checks failed.**\n\n";

    const std::string text = md.str();
    if (!splice.empty()) {
      const std::string begin = "<!-- validation-report:begin -->\n";
      const std::string end = "<!-- validation-report:end -->";
      std::string doc = readFile(splice);
      const auto b = doc.find(begin);
      const auto e = doc.find(end);
      if (b == std::string::npos || e == std::string::npos || e < b)
        throw std::runtime_error(splice + " has no report markers");
      doc.replace(b + begin.size(), e - b - begin.size(), text);
      std::ofstream(splice) << doc;
    }
    if (markdown.empty() ? splice.empty() : markdown == "-") {
      std::cout << text;
    } else if (!markdown.empty()) {
      std::ofstream(markdown) << text;
    }
    return allPassed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "gale_validation_report: " << e.what() << '\n';
    return 1;
  }
}
