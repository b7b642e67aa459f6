// Script parsing (src/app/script.hpp): every command of the documented set parses with its
// numbers and words; typos fail with the source and line.
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "script.hpp"
#include "script_input.hpp"
#include "script_view.hpp"
#include "script_wizard.hpp"

namespace plumbline::app {
namespace {

TEST(Script, ParsesCommandsNumbersAndWords) {
  const Result<std::vector<ScriptCommand>> r = ParseScript(
      "# a comment\n"
      "wait_idle\n"
      "  click 10.5 20 right   # trailing comment\n"
      "drag 1 2 3 4 middle 30\n"
      "search IfcWindow_S1-01 with spaces\n"
      "toggle points off\n"
      "\n"
      "click_image 100.25 50.125\n"
      "quit\n",
      "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 7u);
  const ScriptCommand& click = (*r)[1];
  EXPECT_EQ(click.name, "click");
  EXPECT_EQ(click.line, 3);
  EXPECT_EQ(click.numbers, (std::vector<double>{10.5, 20}));
  EXPECT_EQ(click.args, std::vector<std::string>{"right"});
  const ScriptCommand& drag = (*r)[2];
  EXPECT_EQ(drag.numbers, (std::vector<double>{1, 2, 3, 4, 30}));
  EXPECT_EQ(drag.args, std::vector<std::string>{"middle"});
  EXPECT_EQ((*r)[3].args, std::vector<std::string>{"IfcWindow_S1-01 with spaces"});
  EXPECT_EQ((*r)[4].args, (std::vector<std::string>{"points", "off"}));
  EXPECT_EQ((*r)[5].numbers, (std::vector<double>{100.25, 50.125}));
}

TEST(Script, ErrorsNameTheSourceAndLine) {
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"wait_idle\nclik 1 2\n", "s.txt:2: unknown command 'clik'"},
      {"click 1\n", "s.txt:1: 'click 1': wrong arguments"},
      {"click 1 2 sideways\n", "button 'sideways'"},
      {"move 1 2 3\n", "wrong arguments"},
      {"mode draw\n", "mode 'draw'"},
      {"toggle points maybe\n", "expected on or off"},
      {"search\n", "search needs an argument"},
      {"wait_frames -3\n", "count >= 0"},
  };
  for (const Case& c : cases) {
    const Result<std::vector<ScriptCommand>> r = ParseScript(c.text, "s.txt");
    ASSERT_FALSE(r.ok()) << c.text;
    EXPECT_NE(r.error().message.find(c.expect), std::string::npos) << r.error().message;
  }
}

TEST(Script, AMissingFileIsAnErrorNamingIt) {
  const Result<std::vector<ScriptCommand>> r = LoadScript("/no/such/script.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("/no/such/script.txt"), std::string::npos);
}

// The wizard's commands (script_wizard.hpp), place mode included: a typo fails before the window
// opens, as other commands do.
TEST(Script, WizardCommandsAreCheckedWhenParsed) {
  const Result<std::vector<ScriptCommand>> r = ParseScript(
      "wizard place\nwizard keyframe kf_0013.jpg\nwizard run\nwizard accept /tmp/p.plumbline\n"
      "wizard cancel\n",
      "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 5u);
  EXPECT_EQ((*r)[1].args, (std::vector<std::string>{"keyframe", "kf_0013.jpg"}));
  struct Case {
    const char* text;
    const char* expect;
  };
  const Case cases[] = {
      {"wizard plase\n",
       "s.txt:1: wizard: 'plase' is not run, accept [PATH], undo, reset, again, place, "
       "keyframe NAME or cancel"},
      {"wizard keyframe\n", "wizard keyframe: give the keyframe's image or id"},
      {"wizard place now\n", "wizard place takes no argument"},
  };
  for (const Case& c : cases) {
    const Result<std::vector<ScriptCommand>> bad = ParseScript(c.text, "s.txt");
    ASSERT_FALSE(bad.ok()) << c.text;
    EXPECT_NE(bad.error().message.find(c.expect), std::string::npos) << bad.error().message;
  }
}

// The messages a script's author reads, word for word.
TEST(Script, ErrorMessagesInFull) {
  const std::pair<const char*, const char*> cases[] = {
      {"quit now\n",
       "s.txt:1: 'quit now': wrong arguments for quit (see docs/workstation.md, \"Scripts\")"},
      {"open  \n", "s.txt:1: open needs an argument"},
      {"drag 1 2 3 4 5 up\n", "s.txt:1: button 'up' is not left, right or middle"},
      {"toggle edges 1\n", "s.txt:1: toggle edges '1': expected on or off"},
      {"mode fly\n", "s.txt:1: mode 'fly' is not inspect, measure or register"},
      {"wizard undo 2\n", "s.txt:1: wizard undo takes no argument"},
      {"wizard accept\nwizard keyframe 1 2\n",
       "s.txt:2: 'wizard keyframe 1 2': wrong arguments for wizard (see docs/workstation.md, "
       "\"Scripts\")"},
  };
  for (const auto& [text, expect] : cases) {
    const Result<std::vector<ScriptCommand>> r = ParseScript(text, "s.txt");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().message, expect);
  }
  EXPECT_TRUE(ParseScript("wizard accept\nwizard accept /p.plumbline\n", "s.txt").ok());
}

// What the player reads from a command's words: keys, buttons, modes and layers.
TEST(Script, WordsBecomeKeysButtonsModesAndLayers) {
  bool ctrl = false, shift = false, alt = false;
  EXPECT_EQ(ParseKey("ctrl+s", &ctrl, &shift, &alt), GLFW_KEY_S);
  EXPECT_TRUE(ctrl);
  EXPECT_FALSE(shift || alt);
  EXPECT_EQ(ParseKey("escape", &ctrl, &shift, &alt), GLFW_KEY_ESCAPE);
  EXPECT_EQ(ParseKey("shift+alt+7", &ctrl, &shift, &alt), GLFW_KEY_7);
  EXPECT_TRUE(shift && alt);
  EXPECT_EQ(ParseKey("hyper+s", &ctrl, &shift, &alt), -1);
  EXPECT_EQ(ParseKey("f13", &ctrl, &shift, &alt), -1);
  EXPECT_EQ(MouseButton({}), 0);
  EXPECT_EQ(MouseButton({"right"}), 1);
  EXPECT_EQ(MouseButton({"middle"}), 2);
  EXPECT_EQ(ModeFromName("measure"), Mode::kMeasure);
  EXPECT_EQ(ModeFromName("register"), Mode::kRegister);
  EXPECT_EQ(ModeFromName("inspect"), Mode::kInspect);
  EXPECT_EQ(LayerByName("snap"), &Layers::corner_snap);
  EXPECT_EQ(LayerByName("windows"), &Layers::windows);
  EXPECT_EQ(LayerByName("roof"), nullptr);
}

// `wizard keyframe NAME|ID`: digits are an id, anything else an image (stored name or file name).
TEST(Script, WizardKeyframeFindsAKeyframeByImageOrId) {
  SlamMap map;
  for (int i = 0; i < 3; ++i) {
    Keyframe k;
    k.id = 10 + i;
    k.image = "images/kf_000" + std::to_string(i) + ".jpg";
    map.keyframes.push_back(k);
  }
  EXPECT_EQ(FindKeyframeIndex(map, "kf_0002.jpg").value(), 2);
  EXPECT_EQ(FindKeyframeIndex(map, "images/kf_0001.jpg").value(), 1);
  EXPECT_EQ(FindKeyframeIndex(map, "10").value(), 0);
  const Result<int> missing = FindKeyframeIndex(map, "kf_0099.jpg");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("kf_0099.jpg"), std::string::npos)
      << missing.error().message;
  EXPECT_FALSE(FindKeyframeIndex(map, "7").ok());
}

}  // namespace
}  // namespace plumbline::app
