// `acuav replay` at the command line, without a browser (the page itself is tested in headless
// chromium by scripts/test_browser.sh): bad CSVs exit 2 with one line and write nothing; a missing
// page template exits 1 with one line; with a template the page embeds the CSV's numbers exactly
// (identity: every value parsed back from the page equals the CSV's double) and escapes the title
// (HTML character references; JSON \u escapes inside the <script> element).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using acuav::test::cliWorkDir;
using acuav::test::readText;
using acuav::test::runCli;

const char* const kReplayHeader = "t,x,y,z,phi1p,phi2p,phi3p,phi2,phi3,theta3,theta4";
constexpr int kReplayBadInput = 2;
constexpr int kReplayNoTemplate = 1;

void writeReplayFile(const fs::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

std::size_t replayLineCount(const std::string& s) {
  std::size_t n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

/// Names of the files in `dir` (to see that nothing, not even a temporary file, was left).
std::vector<std::string> replayListing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// A tiny template with the markers of web/replay/template.html.
const char* const kReplayTinyTemplate =
    "<title><!--ACUAV_TITLE--></title><h1><!--ACUAV_TITLE--></h1>"
    "<script type=\"application/json\" id=\"acuav-replay-data\"><!--ACUAV_DATA--></script>";

struct ReplayEnv {  // sets $ACUAV_REPLAY_TEMPLATE for the child processes of one test
  explicit ReplayEnv(const std::string& v) { ::setenv("ACUAV_REPLAY_TEMPLATE", v.c_str(), 1); }
  ~ReplayEnv() { ::unsetenv("ACUAV_REPLAY_TEMPLATE"); }
};

}  // namespace

TEST_CASE("acuav replay: a bad CSV exits 2 with one line naming the problem and writes nothing") {
  if (!acuav::test::haveCli()) return;
  const fs::path dir = cliWorkDir("replay_bad") / "bad";
  fs::create_directories(dir);
  const fs::path tmpl = dir.parent_path() / "template.html";
  writeReplayFile(tmpl, kReplayTinyTemplate);
  ReplayEnv env(tmpl.string());  // so that only the CSV can be at fault
  const std::string row = "0,0,0,0,0,0,0,0,0,0,0\n";
  struct Case {
    const char* name;
    std::string content;  // of bad.csv; "" and exists = false: no file at all
    const char* needle;
    bool exists = true;
  };
  const std::vector<Case> cases = {
      {"empty file", "", "empty file"},
      {"header only", std::string(kReplayHeader) + "\n", "no data rows"},
      {"missing columns", "t,x,y,z\n0,0,0,0\n", "missing column(s) phi1p, phi2p, phi3p, phi2, phi3, theta3, theta4"},
      {"NaN", std::string(kReplayHeader) + "\n" + row + "0.01,0,0,nan,0,0,0,0,0,0,0\n",
       "data row 2, column 'z': expected a finite number, got NaN"},
      {"infinity", std::string(kReplayHeader) + "\n" + "0,inf,0,0,0,0,0,0,0,0,0\n", "got an infinity"},
      {"not a number", std::string(kReplayHeader) + "\n" + "0,abc,0,0,0,0,0,0,0,0,0\n", "expected a number, got 'abc'"},
      {"short row", std::string(kReplayHeader) + "\n" + "0,0,0\n", "has 3 fields, expected 11"},
      {"t decreasing", std::string(kReplayHeader) + "\n" + "1" + row.substr(1) + row, "t decreases"},
      {"repeated column", std::string(kReplayHeader) + ",x\n" + row.substr(0, row.size() - 1) + ",0\n",
       "column 'x' appears twice"},
      {"no such file", "", "cannot open", false},
  };
  for (const Case& c : cases) {
    SECTION(c.name) {
      const fs::path csv = dir / "bad.csv", out = dir / "page.html";
      fs::remove(csv);
      if (c.exists) writeReplayFile(csv, c.content);
      const std::vector<std::string> before = replayListing(dir);
      const auto r = runCli("replay '" + csv.string() + "' --out '" + out.string() + "'", dir.parent_path());
      CHECK(r.status == kReplayBadInput);
      CHECK(replayLineCount(r.err) == 1);
      CHECK(r.err.rfind("acuav: replay: ", 0) == 0);
      CHECK(r.err.find(c.needle) != std::string::npos);
      CHECK(r.out.empty());
      CHECK_FALSE(fs::exists(out));
      CHECK(replayListing(dir) == before);  // no temporary file left either
      INFO(r.err);
    }
  }
}

TEST_CASE("acuav replay: a previous page survives a bad CSV, a missing template exits 1 in one line") {
  if (!acuav::test::haveCli()) return;
  const fs::path dir = cliWorkDir("replay_keep") / "keep";
  fs::create_directories(dir);
  const fs::path csv = dir / "ok.csv", bad = dir / "bad.csv", out = dir / "page.html";
  writeReplayFile(csv, std::string(kReplayHeader) + "\n0,0,0,0,0,0,0,0,0,0,0\n");
  writeReplayFile(bad, "t,x\n0,0\n");
  writeReplayFile(out, "previous page");
  {
    const auto r = runCli("replay '" + bad.string() + "' --out '" + out.string() + "'", dir);
    CHECK(r.status == kReplayBadInput);
    CHECK(readText(out) == "previous page");
  }
  {
    ReplayEnv env((dir / "no_such_template.html").string());
    const auto r = runCli("replay '" + csv.string() + "' --out '" + out.string() + "'", dir);
    CHECK(r.status == kReplayNoTemplate);
    CHECK(replayLineCount(r.err) == 1);
    CHECK(r.err.find("page template") != std::string::npos);
    CHECK(readText(out) == "previous page");
  }
}

TEST_CASE("acuav replay: the page embeds every CSV number exactly and escapes the title") {
  if (!acuav::test::haveCli()) return;
  const fs::path dir = cliWorkDir("replay_ok") / "ok";
  fs::create_directories(dir);
  const fs::path tmpl = dir / "template.html", csv = dir / "traj.csv", out = dir / "page.html";
  writeReplayFile(tmpl, kReplayTinyTemplate);
  // Awkward doubles: 0.1 (not exact in binary), 1/3 to 17 digits, a subnormal, -0, a large value.
  const std::string header = std::string(kReplayHeader) + ",theta3_dot,x_ref,condition";
  const std::vector<std::string> rows = {
      "0,0.1,0.33333333333333331,-0,1e-310,2.5,-3.1415926535897931,0.5,0.25,1234567.8901234567,-7,"
      "-628.27,0.30000000000000004,11.4",
      "0.01,0.2,0.66666666666666663,4.9406564584124654e-324,-1e-300,2.5000000000000004,3,0.5,"
      "0.25,1e300,-7.0000000000000009,-628.5,0.6,11.5"};
  writeReplayFile(csv, header + "\n" + rows[0] + "\n" + rows[1] + "\n");
  ReplayEnv env(tmpl.string());
  const std::string title = "Flight <1> & \"two\" 's'";
  const auto r = runCli("replay '" + csv.string() + "' --out '" + out.string() + "' --title '" +
                            std::string("Flight <1> & \"two\" '\\''s'\\''") + "'",
                        dir);
  REQUIRE(r.status == 0);
  const std::string page = readText(out);
  const std::string html_title = "Flight &lt;1&gt; &amp; &quot;two&quot; &#39;s&#39;";
  CHECK(page.rfind("<title>" + html_title + "</title><h1>" + html_title + "</h1>", 0) == 0);
  const std::string open = "id=\"acuav-replay-data\">", close = "</script>";
  const std::size_t a = page.find(open) + open.size(), b = page.rfind(close);
  REQUIRE(b > a);
  const std::string data = page.substr(a, b - a);
  CHECK(data.find('<') == std::string::npos);  // nothing that could end the <script> element
  const nlohmann::json j = nlohmann::json::parse(data);
  CHECK(j.at("schema") == "acuav-replay/1");
  CHECK(j.at("title") == title);
  CHECK(j.at("rows") == 2);
  CHECK(j.at("geometry").at("l0") == 0.12);  // Table 6.1
  CHECK_FALSE(j.at("columns").contains("condition"));  // not used by the page
  // Every embedded value equals the CSV's double (strtod of the CSV text), bit for bit.
  std::vector<std::string> names;
  {
    std::string cur;
    for (char c : header + ",") {
      if (c == ',') names.push_back(cur), cur.clear();
      else cur += c;
    }
  }
  for (std::size_t row = 0; row < rows.size(); ++row) {
    std::vector<std::string> fields;
    std::string cur;
    for (char c : rows[row] + ",") {
      if (c == ',') fields.push_back(cur), cur.clear();
      else cur += c;
    }
    REQUIRE(fields.size() == names.size());
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == "condition") continue;
      const double expected = std::strtod(fields[k].c_str(), nullptr);
      const double got = j.at("columns").at(names[k]).at(row).get<double>();
      INFO(names[k] << " row " << row << ": " << fields[k]);
      CHECK(got == expected);
    }
  }
  // nlohmann reads "-0" as the integer 0; the page's JSON.parse keeps the sign, so check the text.
  CHECK(data.find("\"z\":[-0,") != std::string::npos);
}

// Text in the page is UTF-8 (the page declares it): a non-ASCII title reaches the HTML and the
// JSON byte for byte; a file name with a byte that is not UTF-8 (0xFF never occurs in UTF-8,
// Unicode Table 3-7) is written with U+FFFD in its place, so the page stays valid UTF-8.
TEST_CASE("acuav replay: a non-ASCII title survives, a non-UTF-8 file name becomes U+FFFD") {
  if (!acuav::test::haveCli()) return;
  const fs::path dir = cliWorkDir("replay_utf8") / "utf8";
  fs::create_directories(dir);
  const fs::path tmpl = dir / "template.html", out = dir / "page.html";
  writeReplayFile(tmpl, kReplayTinyTemplate);
  ReplayEnv env(tmpl.string());
  const std::string rows = std::string(kReplayHeader) + "\n0,0,0,0,0,0,0,0,0,0,0\n";
  const fs::path csv = dir / "traj.csv";
  writeReplayFile(csv, rows);
  const std::string title = "Flug \xC3\xBC" "ber M\xC3\xBCnchen \xE2\x80\x94 3 m/s\xC2\xB2 \xF0\x9F\x9A\x81";  // ü, —, ², U+1F681
  auto r = runCli("replay '" + csv.string() + "' --out '" + out.string() + "' --title '" + title + "'", dir);
  REQUIRE(r.status == 0);
  std::string page = readText(out);
  CHECK(page.rfind("<title>" + title + "</title>", 0) == 0);
  const std::string open = "id=\"acuav-replay-data\">";
  const std::size_t a = page.find(open) + open.size();
  CHECK(nlohmann::json::parse(page.substr(a, page.rfind("</script>") - a)).at("title") == title);

  const fs::path odd = dir / "odd\xFFname.csv";
  writeReplayFile(odd, rows);
  r = runCli("replay '" + odd.string() + "' --out '" + out.string() + "'", dir);
  REQUIRE(r.status == 0);
  page = readText(out);
  CHECK(page.find('\xFF') == std::string::npos);
  const std::string shown = "acuav replay: odd\xEF\xBF\xBDname.csv";
  CHECK(page.rfind("<title>" + shown + "</title>", 0) == 0);
  const std::size_t b = page.find(open) + open.size();
  const nlohmann::json j = nlohmann::json::parse(page.substr(b, page.rfind("</script>") - b));  // throws on invalid UTF-8
  CHECK(j.at("source") == "odd\xEF\xBF\xBDname.csv");
}
