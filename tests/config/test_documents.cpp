// The document model: JSON and XML syntaxes (lossless round trip), parse errors with
// lines, and --set overrides.
#include <gtest/gtest.h>

#include <filesystem>
#include <grainlab/errors.hpp>
#include <grainlab/experiment.hpp>

#include "test_util.hpp"

using namespace grainlab;
namespace fs = std::filesystem;

namespace {
#define EXPECT_HAS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Every JSON type and the texts that could be misread on the way back.
json synthetic() {
  return json::parse(R"({
    "int": 3, "neg": -17, "zero": 0, "big": 18446744073709551615, "float": 1.0, "tiny": 1e-300,
    "pi": 3.141592653589793, "fraction": 0.1, "t": true, "f": false, "nothing": null,
    "empty_string": "", "space": " ", "padded": "  a  ", "numeric_text": "12", "float_text": "1.5e3",
    "true_text": "true", "null_text": "null", "markup": "a<b & c>\"d\"", "lines": "one\ntwo\r\nthree",
    "unicode": "σ' = σ − u", "key with spaces": 1, "1st": "digit key", "xmlish": 2, "": "empty key",
    "entry": {"item": [1, 2]}, "slash/key": "x",
    "empty_array": [], "empty_object": {}, "nested_empty": [[], {}, [[]]],
    "numbers": [1, 2.5, -3e-5, 0], "mixed": [1, "a", null, true, {"k": [false]}],
    "objects": [{"id": "a", "params": {}}, {"id": "b", "params": {"mu_s": 0.6}}],
    "deep": {"a": {"b": {"c": {"d": [1, [2, [3]]]}}}}
  })");
}
}  // namespace

TEST(Documents, SyntheticRoundTripKeepsEveryType) {
  json doc = synthetic();
  std::string xml = json_to_xml(doc);
  json back = xml_to_json(xml);
  EXPECT_EQ(back, doc) << xml;
  // types, not only values: 1.0 stays a float, 3 an integer, "12" a string
  EXPECT_TRUE(back["float"].is_number_float());
  EXPECT_TRUE(back["int"].is_number_integer());
  EXPECT_TRUE(back["numeric_text"].is_string());
  EXPECT_TRUE(back["nothing"].is_null());
  EXPECT_EQ(back.dump(), doc.dump());  // byte-identical JSON
  // and it reads like XML a person writes
  EXPECT_HAS(xml, "<int>3</int>");
  EXPECT_HAS(xml, "<numbers type=\"numbers\">1 2.5 -3e-05 0</numbers>");
  EXPECT_HAS(xml, "<numeric_text type=\"string\">12</numeric_text>");
  EXPECT_HAS(xml, "<entry key=\"key with spaces\">1</entry>");
}

TEST(Documents, EveryShippedExperimentRoundTrips) {
  fs::path dir = fs::path(GRAINLAB_SOURCE_DIR) / "apps" / "experiments";
  int n = 0;
  if (fs::is_directory(dir))
    for (auto& e : fs::directory_iterator(dir)) {
      if (e.path().extension() != ".json") continue;
      json doc = load_document(e.path().string());
      json back = xml_to_json(json_to_xml(doc), e.path().string());
      EXPECT_EQ(back, doc) << e.path();
      // and the other way: XML text -> JSON -> XML text is stable
      EXPECT_EQ(json_to_xml(back), json_to_xml(doc));
      ++n;
    }
  std::cout << "  round-tripped " << n << " experiment(s) from apps/experiments\n";
}

TEST(Documents, LoadsXmlFilesLikeJson) {
  json doc = synthetic();
  auto x = cfgtest::temp_file("doc.xml", json_to_xml(doc));
  auto j = cfgtest::temp_file("doc.json", to_json_text(doc));
  EXPECT_EQ(load_document(x), doc);
  EXPECT_EQ(load_document(j), doc);
}

TEST(Documents, HandWrittenXml) {
  json d = xml_to_json(R"(<?xml version="1.0"?>
<grainlab>
  <experiment>demo</experiment>
  <dem><dt>1e-6</dt><allow_unsafe_dt>false</allow_unsafe_dt></dem>
  <gravity type="numbers">0 0 -9.81</gravity>
  <components type="array">
    <item><id>c</id><plugin>contact/hertz_mindlin</plugin><params type="object"/></item>
  </components>
</grainlab>)");
  EXPECT_EQ(d["experiment"], "demo");
  EXPECT_EQ(d["dem"]["dt"], 1e-6);
  EXPECT_EQ(d["dem"]["allow_unsafe_dt"], false);
  EXPECT_EQ(d["gravity"], json::array({0, 0, -9.81}));
  EXPECT_EQ(d["components"][0]["params"], json::object());
}

TEST(Documents, JsonSyntaxErrorNamesFileAndLine) {
  auto p = cfgtest::temp_file("bad.json", "{\n  \"experiment\": \"x\",\n  \"dem\": {\"dt\": 1e-6,}\n}\n");
  std::string e = input_error([&] { load_document(p); });
  EXPECT_HAS(e, p + ":3:");
  EXPECT_HAS(e, "invalid JSON");
  EXPECT_HAS(input_error([] { load_document("/nonexistent/x.json"); }), "cannot open");
  auto y = cfgtest::temp_file("doc.yaml", "a: 1");
  EXPECT_HAS(input_error([&] { load_document(y); }), "expected a .json or .xml file");
}

TEST(Documents, XmlErrorsNameTheLine) {
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab>\n<a>1</b>\n</grainlab>", "f.xml"); }), "f.xml:2: invalid XML");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab>\n\n<a unit=\"m\">1</a></grainlab>", "f.xml"); }),
             "f.xml:3: <a>: unexpected attribute 'unit'");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a>1</a>\n<a>2</a></grainlab>", "f.xml"); }),
             "f.xml:2: <a>: key 'a' appears twice");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><v type=\"numbers\">1 x</v></grainlab>", "f.xml"); }),
             "'x' is not a number");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><v type=\"array\"><x>1</x></v></grainlab>", "f.xml"); }),
             "array elements must be <item>");
  EXPECT_HAS(input_error([] { xml_to_json("<experiment/>", "f.xml"); }), "root element must be <grainlab>");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a type=\"float\">1</a></grainlab>", "f.xml"); }),
             "unknown type 'float'");
}

TEST(Overrides, SetsValuesByPointer) {
  json d = {{"dem", {{"dt", 1e-6}}}, {"components", {{{"id", "a"}, {"params", {{"mu_s", 0.5}}}}}},
            {"stages", {{{"name", "s"}, {"components", {"a"}}}}}};
  apply_override(d, "/dem/dt=2e-6");
  EXPECT_EQ(d["dem"]["dt"], 2e-6);
  apply_override(d, "/components/0/params/mu_s=0.3");
  EXPECT_EQ(d["components"][0]["params"]["mu_s"], 0.3);
  apply_override(d, "/components/0/params/mode=exact");  // not JSON: a plain string
  EXPECT_EQ(d["components"][0]["params"]["mode"], "exact");
  apply_override(d, "/components/0/params/v=[1,2,3]");
  EXPECT_EQ(d["components"][0]["params"]["v"], json::array({1, 2, 3}));
  apply_override(d, "/components/0/params/flag=true");
  EXPECT_EQ(d["components"][0]["params"]["flag"], true);
  apply_override(d, "/stages/0/components/-=b");
  EXPECT_EQ(d["stages"][0]["components"], json::array({"a", "b"}));
  apply_override(d, "/stages/0/components/0=\"c\"");
  EXPECT_EQ(d["stages"][0]["components"][0], "c");
  apply_override(d, "/experiment=a=b");  // only the first '=' splits
  EXPECT_EQ(d["experiment"], "a=b");
}

TEST(Overrides, ErrorsNameThePointer) {
  json d = {{"dem", {{"dt", 1e-6}}}, {"list", {1, 2}}};
  EXPECT_HAS(input_error([&] { apply_override(d, "/solver/tol=1"); }), "--set /solver/tol=1: /solver does not exist");
  EXPECT_HAS(input_error([&] { apply_override(d, "/list/5=1"); }), "/list is an array of 2 elements");
  EXPECT_HAS(input_error([&] { apply_override(d, "/dem/dt/x=1"); }), "/dem/dt is a number");
  EXPECT_HAS(input_error([&] { apply_override(d, "dem/dt=1"); }), "is not a JSON pointer");
  EXPECT_HAS(input_error([&] { apply_override(d, "/dem/dt"); }), "expected /json/pointer=value");
  EXPECT_EQ(d["dem"]["dt"], 1e-6);  // failed overrides change nothing
}

// Values past what the loader can hold are bad input with the place and the limit (they
// were "run failed: [json.exception.out_of_range...]" with exit 1).
TEST(Documents, OutOfRangeNumbersAndIndicesAreBadInput) {
  auto p = cfgtest::temp_file("huge.json", "{\"experiment\": \"x\", \"dem\": {\"dt\": 1e400}}\n");
  std::string e = input_error([&] { load_document(p); });
  EXPECT_HAS(e, p + ":1:35 (byte 34): invalid JSON: number overflow parsing '1e400'; numbers must fit a double");
  json doc = {{"components", json::array({json::object()})}};
  EXPECT_HAS(input_error([&] { apply_override(doc, "/components/0/x=1e999"); }), "'1e999' is past a double's range");
  EXPECT_HAS(input_error([&] { apply_override(doc, "/components/999999999999999999999/x=1"); }),
             "/components/999999999999999999999 does not exist in the document");
  EXPECT_HAS(input_error([&] { apply_override(doc, "/components/99999999999999999999=1"); }),
             "is an array of 1 elements");
}

// Hostile documents: a key twice in one JSON object (the parser kept the last silently),
// nesting that overflowed the stack (JSON at 1e5 levels, XML at 30,000), end conditions
// nested past 16 levels (their memory doubled per level): each is bad input with its place.
TEST(Documents, DuplicateKeysAndDeepNestingAreBadInput) {
  auto dup = cfgtest::temp_file("dup.json", R"({"experiment": "a", "dem": {"dt": 1e-6, "dt": 2e-6}})");
  EXPECT_HAS(input_error([&] { load_document(dup); }), dup + ": /dem/dt: invalid JSON: key 'dt' appears twice in one object");
  auto dup2 = cfgtest::temp_file("dup2.json", R"({"c": [{"id": "a"}, [1, {"x": 1}], {"p": {"k": 1, "k": 2}}]})");
  EXPECT_HAS(input_error([&] { load_document(dup2); }), dup2 + ": /c/2/p/k: invalid JSON: key 'k' appears twice");
  std::string deep;
  for (int i = 0; i < 100000; ++i) deep += "{\"a\":";
  deep += "1";
  deep += std::string(100000, '}');
  auto dj = cfgtest::temp_file("deep.json", deep);
  EXPECT_HAS(input_error([&] { load_document(dj); }), dj + ":1:1276 (byte 1275): invalid JSON: nested more than 256 levels deep");
  std::string xml = "<grainlab>";
  for (int i = 0; i < 30000; ++i) xml += "<a>";
  for (int i = 0; i < 30000; ++i) xml += "</a>";
  xml += "</grainlab>";
  EXPECT_HAS(input_error([&] { xml_to_json(xml, "deep.xml"); }), "nested more than 256 levels deep");
}

// XML entities: only the five predefined ones and numeric references. A DTD (where entities
// and the "billion laughs" are declared) and any other reference are refused with the line,
// column and byte; pugixml used to skip the DTD and keep "&custom;" as literal text (exit 0).
TEST(Documents, XmlEntitiesOtherThanThePredefinedAreRefused) {
  json ok = xml_to_json("<grainlab><a>x &lt;&gt;&amp;&quot;&apos; &#233;&#xE9;</a><b type=\"string\">&#49;</b>"
                        "<entry key=\"a&amp;b\">1</entry><c><![CDATA[&raw;]]></c></grainlab>",
                        "ok.xml");
  EXPECT_EQ(ok["a"], "x <>&\"' \u00e9\u00e9");
  EXPECT_EQ(ok["a&b"], 1);
  EXPECT_EQ(ok["b"], "1");  // a reference in typed text
  EXPECT_EQ(ok["c"], "&raw;");  // CDATA holds no references
  EXPECT_HAS(input_error([] {
               xml_to_json("<?xml version=\"1.0\"?>\n<!DOCTYPE grainlab [<!ENTITY e \"boom\">]>\n<grainlab><a>&e;</a></grainlab>",
                           "dtd.xml");
             }),
             "dtd.xml:2:");
  EXPECT_HAS(input_error([] { xml_to_json("<!DOCTYPE grainlab SYSTEM \"x.dtd\"><grainlab/>", "sys.xml"); }),
             "a <!DOCTYPE> (DTD, entity declarations) is not allowed");
  std::string e = input_error([] { xml_to_json("<grainlab>\n  <a>x &custom; y</a>\n</grainlab>", "ent.xml"); });
  EXPECT_HAS(e, "ent.xml:2:8 (byte 18): the entity reference '&custom;' is not allowed");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a type=\"&t;\">1</a></grainlab>", "attr.xml"); }),
             "attr.xml:1:20 (byte 19): the entity reference '&t;' is not allowed");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a>fish & chips</a></grainlab>", "bare.xml"); }),
             "bare.xml:1:19 (byte 18): a bare '&'; write it as &amp;");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a>&#xD800;</a></grainlab>", "sur.xml"); }),
             "'&#xD800;' is not a valid character reference");
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab><a>&#0;</a></grainlab>", "nul.xml"); }),
             "'&#0;' is not a valid character reference");
}

// Text that is not UTF-8 (a Latin-1 file, a stray byte, an overlong form, a surrogate) is
// refused with its byte offset in both syntaxes. A Latin-1 XML file used to be read byte
// for byte and fail at the first JSON dump with a library message and exit 1.
TEST(Documents, InvalidUtf8AndLatin1AreRefusedWithTheByte) {
  EXPECT_HAS(input_error([] { xml_to_json("<grainlab>\n<a>caf\xE9</a></grainlab>", "latin1.xml"); }),
             "latin1.xml:2:7 (byte 17): invalid UTF-8 (byte 0xE9); the file looks like Latin-1 text");
  auto j = cfgtest::temp_file("latin1.json", "{\"experiment\": \"caf\xE9\"}");
  EXPECT_HAS(input_error([&] { load_document(j); }), j + ":1:20 (byte 19): invalid UTF-8 (byte 0xE9)");
  for (std::string bad : {std::string("\xC0\xAF"), std::string("\xED\xA0\x80"), std::string("\xF4\x90\x80\x80"),
                          std::string("\xE2\x82"), std::string("\xFF")}) {
    auto f = cfgtest::temp_file("bad_utf8.json", "{\"experiment\": \"" + bad + "\"}");
    EXPECT_HAS(input_error([&] { load_document(f); }), ":1:17 (byte 16): invalid UTF-8") << bad.size();
  }
  EXPECT_EQ(xml_to_json("<grainlab><a>\xCF\x83' \xE2\x88\x92 \xF0\x9F\x98\x80</a></grainlab>", "ok.xml")["a"],
            "\xCF\x83' \xE2\x88\x92 \xF0\x9F\x98\x80");
  EXPECT_HAS(input_error([] {
               xml_to_json("<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n<grainlab><a>1</a></grainlab>", "decl.xml");
             }),
             "decl.xml:1:3 (byte 2): the document declares encoding 'ISO-8859-1'; grainlab reads UTF-8 only");
  json doc = {{"experiment", "x"}};
  EXPECT_HAS(input_error([&] { apply_override(doc, "/experiment=caf\xE9"); }), "invalid UTF-8 (byte 0xE9)");
}
