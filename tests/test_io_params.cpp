// JSON parameter files (include/acuav/io/params_json.hpp).
//
// References:
//  - Table 6.1 of the thesis ("Table 6.1 Numerical Parameters of the UAV"), typed in here by
//    hand, not copied from model.hpp;
//  - the lift fit Eq. (3.48) and the drag fits Eq. (3.53) (coefficients of Eqs. 3.51-3.52);
//  - Eq. (4.23) Kd = 0.7 and Eq. (4.24) C_D = 1.17 (docs/model.md, "Readings of the loads": cDrag takes the fin C_D value);
//  - docs/model.md "Readings of the loads" (errata 15): the fits cross at about 538 and 1046 rad/s; the hand-over is the
//    upper crossing; erratum 5: the Table 6.1 rotor inertia violates the triangle inequality.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "acuav/io/params_json.hpp"

namespace {

using acuav::InvalidParameterError;
using acuav::Model;
using acuav::io::loadModel;
using acuav::io::modelFromJson;
using acuav::io::toJson;

constexpr double kCrossingRelTol = 1e-12;  // the two drag fits at omega_switch, relative

/// A per-process scratch directory, removed with its content when the test program exits.
struct ScratchDir {
  std::filesystem::path path;
  ScratchDir()
      : path(std::filesystem::temp_directory_path() /
             ("acuav_test_io_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

/// A file in the scratch directory, removed at scope exit.
struct TempFile {
  std::string path;
  explicit TempFile(const std::string& name, const std::string& content) {
    static const ScratchDir dir;
    path = (dir.path / name).string();
    std::ofstream(path, std::ios::binary) << content;
  }
  ~TempFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

/// The message of the InvalidParameterError thrown by `f`, or "" if nothing was thrown.
template <typename F> std::string errorOf(F&& f) {
  try {
    f();
  } catch (const InvalidParameterError& e) {
    return e.what();
  }
  return "";
}

double lowFit(const Model& m, double w) { return m.pM2() * w * w + m.pM1() * w; }                 // (3.51)
double highFit(const Model& m, double w) { return m.pM2h() * w * w + m.pM1h() * w + m.pM0h(); }     // (3.52)

}  // namespace

TEST_CASE("defaults equal Table 6.1 and Eqs. (3.48), (3.53), (4.23), (4.24) of the thesis",
          "[io]") {
  // An empty object overrides nothing.
  std::vector<std::string> warnings;
  const Model m = modelFromJson("{}", &warnings);
  // Table 6.1, left column.
  CHECK(m.m1() == 0.5243);
  CHECK(m.m2() == 0.2567);
  CHECK(m.m3() == 0.0221);
  CHECK(m.m4() == 0.0221);
  CHECK(m.J11() == 0.0016);
  CHECK(m.J12() == 0.0016);
  CHECK(m.J13() == 0.0031);
  CHECK(m.J21() == 6.1739e-4);
  CHECK(m.J22() == 6.1739e-4);
  CHECK(m.J23() == 6.7377e-4);
  CHECK(m.J31() == 7.2749e-7);
  CHECK(m.J32() == 7.2749e-7);
  CHECK(m.J41() == 7.2749e-7);
  CHECK(m.J42() == 7.2749e-7);
  CHECK(m.J33() == 3.4093e-5);
  CHECK(m.J43() == 3.4093e-5);
  CHECK(m.c1() == 0.0010);
  CHECK(m.c2() == 0.0076);
  // Table 6.1, right column.
  CHECK(m.b0() == 0.1100);
  CHECK(m.l0() == 0.1200);
  CHECK(m.d0() == 0.0750);
  CHECK(m.h0() == 0.1100);
  CHECK(m.h1() == 0.1100);
  CHECK(m.h_hub() == 0.0120);
  CHECK(m.r_shaft() == 0.0030);
  CHECK(m.tp() == 0.0050);
  CHECK(m.hf() == 0.0200);
  CHECK(m.lf() == 0.0569);
  CHECK(m.CD() == 1.17);
  CHECK(m.g() == 9.8100);
  // Eq. (3.48).
  CHECK(m.pF1() == 1.346e-10);
  CHECK(m.pF2() == 1.027e-5);
  // Eq. (3.53).
  CHECK(m.pM1() == 6.779e-5);
  CHECK(m.pM2() == 1.44e-6);
  CHECK(m.pM0h() == 7.674);
  CHECK(m.pM1h() == -0.02154);
  CHECK(m.pM2h() == 1.508e-5);
  // Eqs. (4.23), (4.24).
  CHECK(m.Kd() == 0.7);
  CHECK(m.cDrag() == 1.17);
  // Chapter 5 / docs/model.md "Reference figures": legs 120 degrees apart, phi3'' = 0.
  CHECK(m.gamma() == Approx(2 * M_PI / 3).epsilon(1e-15));
  CHECK(m.phi3pp() == 0.0);
  // docs/model.md "Reference figures": total mass 0.8252 kg.
  CHECK(m.totalMass() == Approx(0.8252).epsilon(1e-12));

  // Every field equals the default-constructed model (nothing is lost on the way).
#define ACUAV_CHECK_DEFAULT(name, def, kind) CHECK(m.name() == Model().name());
  ACUAV_MODEL_PARAMETERS(ACUAV_CHECK_DEFAULT)
#undef ACUAV_CHECK_DEFAULT
}

TEST_CASE("omega_switch default is the upper root of Eq. (3.51) = Eq. (3.52) (closed form)",
          "[io]") {
  const Model m = modelFromJson("{}");
  // docs/model.md, "Readings of the loads": the fits cross at about 538 and 1046 rad/s.
  CHECK(m.omega_switch() == Approx(1046.58).margin(0.01));
  // Closed form of (pM2h - pM2) w^2 + (pM1h - pM1) w + pM0h = 0, typed from Eq. (3.53).
  const double a = 1.508e-5 - 1.44e-6, b = -0.02154 - 6.779e-5, c = 7.674;
  const double disc = b * b - 4 * a * c;
  REQUIRE(disc > 0);
  const double upper = (-b + std::sqrt(disc)) / (2 * a), lower = (-b - std::sqrt(disc)) / (2 * a);
  CHECK(m.omega_switch() == Approx(upper).epsilon(1e-12));
  CHECK(lower == Approx(537.6).margin(0.5));
  // Both fits give the same moment there: the hand-over is continuous.
  CHECK(std::abs(lowFit(m, m.omega_switch()) - highFit(m, m.omega_switch())) <=
        kCrossingRelTol * lowFit(m, m.omega_switch()));
  // ... and positive (the high-speed fit dips below zero near 714 rad/s, below the hand-over).
  CHECK(lowFit(m, m.omega_switch()) > 0);
  CHECK(highFit(m, 714.0) < 0);
}

TEST_CASE("a derived omega_switch stays derived: toJson(m) with another pM1 reads back with the closed-form "
          "crossing of the new fits, a given one stays given", "[io]") {
  // Reference: the upper root of (pM2h - pM2) w^2 + (pM1h - pM1) w + pM0h = 0, Eq. (3.53), typed
  // here for pM1 = 7e-5 and the other fits of Table 6.1.
  const double pM1 = 7e-5;
  const double a = 1.508e-5 - 1.44e-6, b = -0.02154 - pM1, c = 7.674;
  const double upper = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  const Model m;  // omega_switch derived from Table 6.1's fits
  CHECK_FALSE(m.omegaSwitchGiven());
  nlohmann::json j = toJson(m);
  CHECK_FALSE(j.contains("omega_switch"));
  j["pM1"] = pM1;
  const Model other = modelFromJson(j);
  CHECK(other.omega_switch() == Approx(upper).epsilon(1e-12));
  CHECK(other.omega_switch() != m.omega_switch());
  CHECK(other == modelFromJson(nlohmann::json{{"pM1", pM1}}));  // the same as a fresh model
  // A changed copy (with()) derives it again from the changed fit.
  const Model changed = m.with([&](acuav::ModelParameters& p) { p.pM1 = pM1; });
  CHECK(changed.omega_switch() == other.omega_switch());
  // Given (the file's key, or setOmegaSwitch()): kept, written, and not derived again.
  const Model given = modelFromJson(R"({"omega_switch": 900})");
  CHECK(given.omegaSwitchGiven());
  nlohmann::json g = toJson(given);
  CHECK(g["omega_switch"] == 900.0);
  g["pM1"] = pM1;
  CHECK(modelFromJson(g).omega_switch() == 900.0);
  const Model set = m.with([&](acuav::ModelParameters& p) {
    p.setOmegaSwitch(950.0);
    p.pM1 = pM1;
  });
  CHECK(set.omega_switch() == 950.0);
  CHECK(set.with([&](acuav::ModelParameters& p) { p.pM1 = 2 * pM1; }).omega_switch() == 950.0);
}

TEST_CASE("a subset of keys overrides Table 6.1, the rest keeps its defaults", "[io]") {
  const Model d;
  const Model m = modelFromJson(R"({"m1": 0.6, "l0": 0.13, "phi3pp": 0.2, "g": 0})");
  CHECK(m.m1() == 0.6);
  CHECK(m.l0() == 0.13);
  CHECK(m.phi3pp() == 0.2);
  CHECK(m.g() == 0.0);  // g = 0 is allowed (conservation checks)
  CHECK(m.m2() == d.m2());
  CHECK(m.J33() == d.J33());
  CHECK(m.omega_switch() == d.omega_switch());

  SECTION("integers are numbers") {
    const Model k = modelFromJson(R"({"m1": 1})");
    CHECK(k.m1() == 1.0);
  }
  SECTION("comments are allowed") {
    const Model k = modelFromJson("{\n  // measured on the prototype\n  \"m1\": 0.55 /* kg */\n}");
    CHECK(k.m1() == 0.55);
  }
  SECTION("omega_switch is recomputed from overridden drag fits (closed form)") {
    const Model k = modelFromJson(R"({"pM0h": 7.0})");
    CHECK(k.omega_switch() != d.omega_switch());
    CHECK(k.omega_switch() == Approx(k.dragFitCrossing()).epsilon(1e-15));
    CHECK(std::abs(lowFit(k, k.omega_switch()) - highFit(k, k.omega_switch())) <=
          kCrossingRelTol * lowFit(k, k.omega_switch()));
  }
  SECTION("an explicit omega_switch is kept") {
    const Model k = modelFromJson(R"({"pM0h": 7.0, "omega_switch": 900})");
    CHECK(k.omega_switch() == 900.0);
  }
  SECTION("drag fits that never cross need an explicit omega_switch") {
    const std::string msg = errorOf([] { modelFromJson(R"({"pM0h": 100})"); });
    CHECK_THAT(msg, Catch::Contains("omega_switch"));
    CHECK(modelFromJson(R"({"pM0h": 100, "omega_switch": 800})").omega_switch() == 800.0);
  }
  SECTION("the nlohmann::json overload") {
    const Model k = modelFromJson(nlohmann::json{{"m3", 0.03}, {"m4", 0.03}});
    CHECK(k.m3() == 0.03);
    CHECK(k.m4() == 0.03);
  }
}

TEST_CASE("round trip toJson -> modelFromJson reproduces every parameter exactly (identity)",
          "[io]") {
  // Values that have no short decimal form, so that a lossy writer would show.
  const Model m = Model().with([](acuav::ModelParameters& p) {
    p.m1 = 1.0 / 3.0;
    p.J13 = std::nextafter(0.0031, 1.0);
    p.c2 = -1e-3 / 7.0;
    p.pM1h = -0.02154 * (1 + 1e-15);
    p.setOmegaSwitch(1046.5776665742942 + 1.0 / 9.0);  // given: written (a derived one is not)
    p.phi3pp = M_PI / 7;
  });
  const nlohmann::json j = toJson(m);
  // Every key is written.
#define ACUAV_CHECK_KEY(name, def, kind) CHECK(j.contains(#name));
  ACUAV_MODEL_PARAMETERS(ACUAV_CHECK_KEY)
#undef ACUAV_CHECK_KEY
  CHECK(j.size() == acuav::io::detail::parameterNames().size());

  const Model back = modelFromJson(j.dump());
#define ACUAV_CHECK_SAME(name, def, kind) CHECK(back.name() == m.name());
  ACUAV_MODEL_PARAMETERS(ACUAV_CHECK_SAME)
#undef ACUAV_CHECK_SAME

  SECTION("through a file: saveModel -> loadModel") {
    TempFile f("roundtrip.json", "");
    acuav::io::saveModel(m, f.path);
    const Model fromFile = loadModel(f.path);
#define ACUAV_CHECK_FILE(name, def, kind) CHECK(fromFile.name() == m.name());
    ACUAV_MODEL_PARAMETERS(ACUAV_CHECK_FILE)
#undef ACUAV_CHECK_FILE
  }
}

TEST_CASE("file errors name the path and say what was expected", "[io][errors]") {
  SECTION("missing file") {
    const std::string msg = errorOf([] { loadModel("/nonexistent/acuav/params.json"); });
    CHECK_THAT(msg, Catch::Contains("/nonexistent/acuav/params.json"));
    CHECK_THAT(msg, Catch::Contains("No such file"));
  }
  SECTION("a directory") {
    const std::string dir = std::filesystem::temp_directory_path().string();
    CHECK_THAT(errorOf([&] { loadModel(dir); }), Catch::Contains("directory"));
  }
  SECTION("empty file") {
    TempFile f("empty.json", "");
    const std::string msg = errorOf([&] { loadModel(f.path); });
    CHECK_THAT(msg, Catch::Contains(f.path));
    CHECK_THAT(msg, Catch::Contains("empty"));
    TempFile g("blank.json", "  \n\t\n");
    CHECK_THAT(errorOf([&] { loadModel(g.path); }), Catch::Contains("empty"));
  }
  SECTION("truncated JSON gives the parser's byte position") {
    TempFile f("truncated.json", "{\"m1\": 0.5, \"m2\": ");
    const std::string msg = errorOf([&] { loadModel(f.path); });
    CHECK_THAT(msg, Catch::Contains(f.path));
    CHECK_THAT(msg, Catch::Contains("malformed JSON at byte 19"));
  }
  SECTION("malformed JSON (trailing comma, single quotes, trailing junk)") {
    for (const char* text : {R"({"m1": 0.5,})", R"({'m1': 0.5})", R"({"m1": 0.5} x)", "{m1: 1}"}) {
      INFO(text);
      CHECK_THAT(errorOf([&] { modelFromJson(text); }), Catch::Contains("malformed JSON at byte"));
    }
  }
  SECTION("binary garbage") {
    const std::string elf("\x7f" "ELF\x02\x01\x01\x00\x00\x00", 10);
    TempFile f("garbage.json", elf);
    const std::string msg = errorOf([&] { loadModel(f.path); });
    CHECK_THAT(msg, Catch::Contains(f.path));
    CHECK_THAT(msg, Catch::Contains("binary"));
    // Invalid UTF-8 without control bytes is still a parse error, not a crash.
    CHECK_FALSE(errorOf([] { modelFromJson("\xff\xfe\xfd"); }).empty());
  }
  SECTION("top level not an object") {
    for (const char* text : {"[1, 2]", "0.5", "\"m1\"", "null", "true"}) {
      INFO(text);
      CHECK_THAT(errorOf([&] { modelFromJson(text); }),
                 Catch::Contains("expected a JSON object of parameters at the top level"));
    }
  }
}

TEST_CASE("key errors name the key, the expectation and what came", "[io][errors]") {
  SECTION("unknown key, with the closest known key") {
    const std::string msg = errorOf([] { modelFromJson(R"({"omega_swich": 1000})"); });
    CHECK_THAT(msg, Catch::Contains("unknown parameter 'omega_swich'"));
    CHECK_THAT(msg, Catch::Contains("did you mean 'omega_switch'"));
    CHECK_THAT(errorOf([] { modelFromJson(R"({"M1": 1})"); }), Catch::Contains("did you mean 'm1'"));
    // Far from every key: the list of keys instead.
    const std::string far = errorOf([] { modelFromJson(R"({"wingspan": 1})"); });
    CHECK_THAT(far, Catch::Contains("unknown parameter 'wingspan'"));
    CHECK_THAT(far, Catch::Contains("phi3pp"));
  }
  SECTION("wrong type: string, boolean, null, array, object") {
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"({"m1": "0.5"})", "got string \"0.5\""},
        {R"({"m1": true})", "got boolean true"},
        {R"({"m1": null})", "got null"},
        {R"({"m1": [0.5]})", "got array [0.5]"},
        {R"({"m1": {"value": 0.5}})", "got object"}};
    for (const auto& c : cases) {
      const std::string& text = c.first;
      const std::string& got = c.second;
      INFO(text);
      const std::string msg = errorOf([&] { modelFromJson(text); });
      CHECK_THAT(msg, Catch::Contains("parameter 'm1': expected a number"));
      CHECK_THAT(msg, Catch::Contains(got));
    }
  }
  SECTION("duplicate keys (nlohmann alone would keep the last silently)") {
    const std::string msg = errorOf([] { modelFromJson(R"({"m1": 0.5, "m2": 0.2, "m1": 0.6})"); });
    CHECK_THAT(msg, Catch::Contains("parameter 'm1'"));
    CHECK_THAT(msg, Catch::Contains("duplicate"));
    TempFile f("dup.json", R"({"Kd": 0.7, "Kd": 0.8})");
    const std::string fmsg = errorOf([&] { loadModel(f.path); });
    CHECK_THAT(fmsg, Catch::Contains(f.path));
    CHECK_THAT(fmsg, Catch::Contains("'Kd'"));
  }
  SECTION("numbers that overflow a double (1e999 would be inf)") {
    for (const char* text : {R"({"J11": 1e999})", R"({"J11": -1e400})"}) {
      INFO(text);
      const std::string msg = errorOf([&] { modelFromJson(text); });
      CHECK_THAT(msg, Catch::Contains("parameter 'J11'"));
      CHECK_THAT(msg, Catch::Contains("finite"));
    }
  }
  SECTION("NaN / Infinity literals are not JSON") {
    for (const char* text : {R"({"m1": NaN})", R"({"m1": Infinity})", R"({"m1": -inf})"}) {
      INFO(text);
      const std::string msg = errorOf([&] { modelFromJson(text); });
      CHECK_THAT(msg, Catch::Contains("malformed JSON at byte"));
      CHECK_THAT(msg, Catch::Contains("NaN or Infinity"));
    }
  }
  SECTION("NaN / Inf in an nlohmann::json object built in code") {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    CHECK_THAT(errorOf([&] { modelFromJson(nlohmann::json{{"c1", nan}}); }),
               Catch::Contains("parameter 'c1': expected a finite number"));
    CHECK_THAT(errorOf([&] { modelFromJson(nlohmann::json{{"c2", inf}}); }),
               Catch::Contains("parameter 'c2': expected a finite number"));
  }
}

TEST_CASE("Model::validate() errors come through and name the key", "[io][errors]") {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"m1": -1})", "parameter 'm1'"},          // non-positive mass
      {R"({"m2": 0})", "parameter 'm2'"},           // massless platform is opt-in only
      {R"({"J11": 0})", "parameter 'J11'"},         // inertia not positive definite
      {R"({"J23": -1e-4})", "parameter 'J23'"},
      {R"({"J31": 1e-6})", "parameter 'J32'"},      // rotor not axisymmetric: J31 != J32
      {R"({"J42": 1e-6})", "parameter 'J42'"},      // J41 != J42
      {R"({"l0": 0})", "parameter 'l0'"},           // lengths are positive
      {R"({"Kd": -0.1})", "parameter 'Kd'"},        // non-negative coefficients
      {R"({"omega_switch": -5})", "parameter 'omega_switch'"}};
  for (const auto& c : cases) {
    const std::string& text = c.first;
    const std::string& key = c.second;
    INFO(text);
    CHECK_THAT(errorOf([&] { modelFromJson(text); }), Catch::Contains(key));
  }
  SECTION("the loader prefixes the path") {
    TempFile f("negative_mass.json", R"({"m1": -1})");
    const std::string msg = errorOf([&] { loadModel(f.path); });
    CHECK_THAT(msg, Catch::StartsWith("parameter file '" + f.path + "'"));
    CHECK_THAT(msg, Catch::Contains("parameter 'm1': expected a positive value, got -1"));
  }
  SECTION("ValidateOptions pass through: the massless platform of Chapter 5 is opt-in") {
    const char* text = R"({"m2": 0, "J21": 0, "J22": 0, "J23": 0})";
    CHECK_FALSE(errorOf([&] { modelFromJson(text); }).empty());
    Model::ValidateOptions opt;
    opt.allow_massless_platform = true;
    CHECK(modelFromJson(text, nullptr, opt).m2() == 0.0);
  }
}

TEST_CASE("Table 6.1 rotor inertia warns about the triangle inequality (erratum 5)", "[io]") {
  std::vector<std::string> warnings;
  modelFromJson("{}", &warnings);
  // J31 + J32 = 1.45e-6 < J33 = 3.41e-5, for both rotors.
  REQUIRE(warnings.size() == 2);
  CHECK_THAT(warnings[0], Catch::Contains("B3") && Catch::Contains("triangle inequality"));
  CHECK_THAT(warnings[1], Catch::Contains("B4") && Catch::Contains("triangle inequality"));

  SECTION("warnings are appended, not replaced; the file loader reports them too") {
    TempFile f("thesis.json", toJson(Model()).dump(2));
    std::vector<std::string> more = {"earlier"};
    loadModel(f.path, &more);
    CHECK(more.size() == 3);
    CHECK(more[0] == "earlier");
  }
  SECTION("a physically consistent rotor (thin disc: J33 <= 2 J31) has no warning") {
    std::vector<std::string> none;
    modelFromJson(R"({"J31": 1.71e-5, "J32": 1.71e-5, "J41": 1.71e-5, "J42": 1.71e-5})", &none);
    CHECK(none.empty());
  }
}

namespace {

namespace fs = std::filesystem;
using acuav::io::kMaxJsonDepth;
using acuav::io::kMaxJsonFileBytes;
using acuav::io::detail::JsonTextError;

/// `{"m1": [[...]]}` whose value is `arrays` arrays deep: the text is arrays + 1 levels deep.
std::string paramsNested(std::size_t arrays) {
  return "{\"m1\": " + std::string(arrays, '[') + std::string(arrays, ']') + "}";
}

const std::string kTooDeep = "expected at most 64 levels of nested arrays and objects, got more";

}  // namespace

// The limits of the JSON inputs (json_reader.hpp, input_file.hpp). References: the documented
// limits (docs/cli.md: kMaxJsonDepth = 64 levels, the top-level value counting as 1;
// kMaxJsonFileBytes = 64 MiB), the depth of texts built here by hand (n brackets open n
// levels), the sizes of sparse files made here.

TEST_CASE("JSON nested up to kMaxJsonDepth levels is read, one level more is refused (documented limit)",
          "[io][errors]") {
  REQUIRE(kMaxJsonDepth == 64);
  // 64 levels: parsed, then refused by the loader as the wrong type (its message describes the
  // value, which recurses over it).
  const std::string at_limit = errorOf([] { modelFromJson(paramsNested(kMaxJsonDepth - 1)); });
  CHECK_THAT(at_limit, Catch::StartsWith("parameter 'm1': expected a number, got array [[[["));
  // 65 levels: refused while parsing, naming the key.
  CHECK(errorOf([] { modelFromJson(paramsNested(kMaxJsonDepth)); }) == "parameter 'm1': " + kTooDeep);
  // 100 000 levels (200 kB): the same one line, no stack overflow.
  CHECK(errorOf([] { modelFromJson(paramsNested(100000)); }) == "parameter 'm1': " + kTooDeep);
}

TEST_CASE("the depth error names the keys down to the first array, at most 80 characters", "[io][errors]") {
  SECTION("a top-level array: no field") {
    try {
      acuav::io::detail::parseJsonStrict(std::string(65, '[') + std::string(65, ']'));
      FAIL("65 levels were accepted");
    } catch (const JsonTextError& e) {
      CHECK(e.kind() == JsonTextError::Kind::kTooDeep);
      CHECK(e.field().empty());
      CHECK(std::string(e.what()) == kTooDeep);
    }
  }
  SECTION("nested objects: the path of their keys, cut to 80 characters") {
    std::string text;
    for (int i = 0; i < 100000; ++i) text += "{\"ab\": ";
    text += "1" + std::string(100000, '}');
    try {
      acuav::io::detail::parseJsonStrict(text);
      FAIL("100 000 levels were accepted");
    } catch (const JsonTextError& e) {
      CHECK(e.kind() == JsonTextError::Kind::kTooDeep);
      // The 64 keys of the levels read, joined by dots (191 characters), cut to 77 and "...".
      std::string path;
      for (std::size_t i = 0; i < kMaxJsonDepth; ++i) path += (i ? ".ab" : "ab");
      REQUIRE(path.size() == 191);
      CHECK(e.field() == path.substr(0, 77) + "...");
    }
  }
  SECTION("brackets in strings and comments open no level") {
    const std::string brackets(100000, '[');
    CHECK_THAT(errorOf([&] { modelFromJson("{\"m1\": \"" + brackets + "\"}"); }),
               Catch::StartsWith("parameter 'm1': expected a number, got string \"[[["));
    CHECK(modelFromJson("// " + brackets + "\n{\"m1\": 0.6 /* " + brackets + " */}").m1() == 0.6);
  }
}

TEST_CASE("parameter files: not a regular file, or over kMaxJsonFileBytes, is refused before it is read",
          "[io][errors]") {
  REQUIRE(kMaxJsonFileBytes == std::uintmax_t{64} << 20);
  const TempFile probe("probe.json", "");
  const fs::path dir = fs::path(probe.path).parent_path();
  SECTION("a character device") {
    CHECK(errorOf([] { loadModel("/dev/zero"); }) == "parameter file '/dev/zero': not a regular file (a character device)");
  }
  SECTION("a directory") {
    const std::string d = dir.string();
    CHECK(errorOf([&] { loadModel(d); }) == "parameter file '" + d + "': not a regular file (a directory)");
  }
  SECTION("a FIFO (opening it would block)") {
    const fs::path fifo = dir / "fifo.json";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    CHECK(errorOf([&] { loadModel(fifo.string()); }) == "parameter file '" + fifo.string() + "': not a regular file (a FIFO)");
    fs::remove(fifo);
  }
  SECTION("one byte over the limit, and the limit itself (sparse files of zeros)") {
    const TempFile file("big.json", "");
    const fs::path big = file.path;
    fs::resize_file(big, kMaxJsonFileBytes + 1);
    CHECK(errorOf([&] { loadModel(big.string()); }) ==
          "parameter file '" + big.string() + "': too large (67108865 bytes, the limit is 67108864)");
    fs::resize_file(big, kMaxJsonFileBytes);  // read in full: refused for its content
    CHECK_THAT(errorOf([&] { loadModel(big.string()); }), Catch::Contains("binary data (control byte 0x0 at byte 0)"));
  }
  SECTION("a missing file keeps the system's reason") {
    CHECK(errorOf([] { loadModel("/nonexistent/p.json"); }) ==
          "cannot open parameter file '/nonexistent/p.json': No such file or directory");
  }
}

TEST_CASE("readInputFile() stops at the limit where the size is not known in advance (/proc)", "[io][errors]") {
  // /proc/self/maps is a regular file of size 0 whose content is longer than 16 bytes.
  REQUIRE(fs::file_size("/proc/self/maps") == 0);
  try {
    acuav::io::detail::readInputFile("/proc/self/maps", 16);
    FAIL("read past the limit");
  } catch (const acuav::io::detail::InputFileError& e) {
    CHECK_FALSE(e.cannotOpen());
    CHECK(std::string(e.what()) == "too large (over 16 bytes, the limit is 16)");
  }
}
