// Placeholder translation unit so the io library exists from the first build;
// the scenario and robot.yaml readers live here.
namespace am_planning::io {}
