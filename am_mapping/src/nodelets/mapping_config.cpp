// Fills MappingConfig from the parameter server, fail-fast (config/mapping.yaml documents it).
#include "am_mapping/nodelets/mapping_config.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <sstream>

#include "am_mapping/ros/param_loader.h"

namespace am_mapping {
namespace {

using XmlRpc::XmlRpcValue;

bool number(XmlRpcValue& v, double* out) {
  if (v.getType() == XmlRpcValue::TypeDouble) *out = static_cast<double>(v);
  else if (v.getType() == XmlRpcValue::TypeInt) *out = static_cast<int>(v);
  else return false;
  return true;
}

/// item[key] as a list of 3 numbers into *out; absent: keeps *out unless required.
bool vector3(XmlRpcValue& item, const std::string& key, bool required, Eigen::Vector3d* out, std::ostringstream& why) {
  if (!item.hasMember(key)) {
    if (required) why << key << " is required; ";
    return !required;
  }
  XmlRpcValue& v = item[key];
  bool ok = v.getType() == XmlRpcValue::TypeArray && v.size() == 3;
  for (int k = 0; ok && k < 3; ++k) ok = number(v[k], &(*out)(k));
  if (!ok) why << key << " must be a list of 3 numbers; ";
  return ok;
}

bool scalar(XmlRpcValue& item, const std::string& key, double* out, std::ostringstream& why) {
  if (!item.hasMember(key)) {
    why << key << " is required; ";
    return false;
  }
  if (!number(item[key], out)) {
    why << key << " must be a number; ";
    return false;
  }
  return true;
}

bool text(XmlRpcValue& item, const std::string& key, std::string* out, std::ostringstream& why) {
  if (!item.hasMember(key) || item[key].getType() != XmlRpcValue::TypeString) {
    why << key << " is required (a string); ";
    return false;
  }
  *out = static_cast<std::string>(item[key]);
  return true;
}

/// The keys a body of `shape` may have: anything else is a typo and refused.
const std::set<std::string>& allowedKeys(SelfBodyShape shape) {
  static const std::set<std::string> sphere{"name", "frame", "shape", "margin", "centre", "radius"};
  static const std::set<std::string> box{"name", "frame", "shape", "margin", "centre", "rpy", "half_extents"};
  static const std::set<std::string> capsule{"name", "frame", "shape", "margin", "a", "b", "radius"};
  return shape == SelfBodyShape::kSphere ? sphere : shape == SelfBodyShape::kBox ? box : capsule;
}

/// One entry of self_filter/bodies; empty when good, else the reason.
std::string parseBody(XmlRpcValue& item, SelfBody* body) {
  std::ostringstream why;
  if (item.getType() != XmlRpcValue::TypeStruct) return "must be a mapping {name, frame, shape, margin, ...}";
  text(item, "name", &body->name, why);
  text(item, "frame", &body->frame, why);
  std::string shape;
  if (!text(item, "shape", &shape, why)) return why.str();
  if (!selfBodyShapeFromString(shape, &body->shape)) return why.str() + "shape must be sphere, box or capsule (got '" + shape + "')";
  for (auto it = item.begin(); it != item.end(); ++it)
    if (!allowedKeys(body->shape).count(it->first)) why << "unknown key '" << it->first << "' for a " << shape << "; ";
  scalar(item, "margin", &body->margin, why);
  if (body->shape != SelfBodyShape::kBox) scalar(item, "radius", &body->radius, why);
  if (body->shape == SelfBodyShape::kCapsule) {
    vector3(item, "a", true, &body->a, why);
    vector3(item, "b", true, &body->b, why);
  } else {
    vector3(item, "centre", false, &body->centre, why);
  }
  if (body->shape == SelfBodyShape::kBox) {
    vector3(item, "half_extents", true, &body->half_extents, why);
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    vector3(item, "rpy", false, &rpy, why);  // rad, about the fixed axes (as URDF)
    body->rotation = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
  }
  if (why.str().empty()) return body->validate();
  return why.str();
}

/// self_filter/bodies: absent or an empty list = no self-filter; any bad entry is refused.
void loadSelfBodies(const ros::NodeHandle& pnh, ros_util::ParamLoader& p, std::vector<SelfBody>* out) {
  const std::string key = "self_filter/bodies";
  XmlRpcValue list;
  if (!pnh.hasParam(key)) return;
  if (!pnh.getParam(key, list) || list.getType() != XmlRpcValue::TypeArray) {
    p.reject(p.resolve(key) + " must be a list of bodies");
    return;
  }
  std::set<std::string> names;
  for (int i = 0; i < list.size(); ++i) {
    SelfBody body;
    const std::string why = parseBody(list[i], &body);
    if (!why.empty()) {
      p.reject(p.resolve(key) + "[" + std::to_string(i) + "] ('" + body.name + "'): " + why);
    } else if (!names.insert(body.name).second) {
      p.reject(p.resolve(key) + "[" + std::to_string(i) + "]: a second body named '" + body.name + "'");
    } else {
      out->push_back(body);
    }
  }
}

void loadColor(ros_util::ParamLoader& p, std_msgs::ColorRGBA* c) {
  Eigen::Vector4d v(1.0, 1.0, 0.6, 0.8);
  p.fixedVector<4>("frontier_color", v, false);
  if ((v.array() < 0.0).any() || (v.array() > 1.0).any() || !v.allFinite())
    p.reject(p.resolve("frontier_color") + " must be [r, g, b, a] in 0..1");
  c->r = float(v(0));
  c->g = float(v(1));
  c->b = float(v(2));
  c->a = float(v(3));
}

/// The parameters of the map built from clouds (sensing): clouds, bubble, status, snapshots.
void loadOnline(ros_util::ParamLoader& p, MappingConfig& c) {
  p.optional("max_range", c.cloud.max_range);
  p.optional("downsample_voxel", c.cloud.downsample_voxel);
  p.optional("max_cloud_points", c.max_cloud_points);
  p.optional("max_cloud_age", c.max_cloud_age_s);
  p.optional("max_cloud_future", c.max_cloud_future_s);
  p.optional("odom_topic", c.odom_topic);
  p.optional("free_bubble_radius", c.free_bubble_radius);
  p.optional("expect_clouds", c.expect_clouds);
  p.optional("sensor_timeout", c.sensor_timeout_s);
  p.optional("publish_snapshots", c.publish_snapshots);
  loadColor(p, &c.frontier_color);
}

}  // namespace

MappingConfig MappingConfig::load(const ros::NodeHandle& pnh, const std::string& owner) {
  MappingConfig c;
  ros_util::ParamLoader p(pnh, owner);
  p.required("frame_id", c.frame_id);
  p.vector3("bounds_min", c.bounds_min, false);
  p.vector3("bounds_max", c.bounds_max, false);
  p.optional("resolution", c.resolution);
  p.optional("map_file", c.map_file);
  p.optional("scenario", c.scenario);
  p.optional("unknown_space", c.unknown_space);
  p.optional("shared_map_name", c.shared_map_name);
  p.optional("insert_period", c.insert_period_s);
  p.optional("markers_period", c.markers_period_s);
  p.optional("tf_timeout", c.tf_timeout_s);
  loadOnline(p, c);
  loadSelfBodies(pnh, p, &c.self_bodies);
  p.optional("inflation_radius", c.corridor.inflation_radius);
  p.optional("local_box_half_size", c.corridor.local_box_half_size);
  p.optional("shrink_distance", c.corridor.shrink_distance);
  p.optional("ompl_time_limit", c.corridor.ompl_time_limit_s);
  p.optional("jps_time_limit", c.corridor.jps_time_limit_s);
  p.optional("jps_coarse_factor", c.corridor.jps_coarse_factor);
  p.optional("jps_jump_tables", c.corridor.jps_jump_tables);
  p.optional("search_method", c.search_method);
  p.reject(c.validate(pnh));
  p.finish();
  return c;
}

std::string MappingConfig::validate(const ros::NodeHandle& pnh) const {
  std::ostringstream why;
  const std::string ns = pnh.getNamespace() + "/";
  if (frame_id.empty()) why << ns << "frame_id must not be empty; ";
  if ((bounds_min.array() >= bounds_max.array()).any()) why << ns << "bounds_min must be < bounds_max per axis; ";
  if (!(resolution > 0.0)) why << ns << "resolution must be > 0 (got " << resolution << "); ";
  if (!(insert_period_s > 0.0)) why << ns << "insert_period must be > 0 (got " << insert_period_s << "); ";
  if (!(markers_period_s >= 0.0)) why << ns << "markers_period must be >= 0 (got " << markers_period_s << "); ";
  if (!(tf_timeout_s >= 0.0)) why << ns << "tf_timeout must be >= 0 (got " << tf_timeout_s << "); ";
  if (!(cloud.max_range > 0.0)) why << ns << "max_range must be > 0 (got " << cloud.max_range << "); ";
  if (!(cloud.downsample_voxel >= 0.0)) why << ns << "downsample_voxel must be >= 0; ";
  if (max_cloud_points < 1) why << ns << "max_cloud_points must be >= 1 (got " << max_cloud_points << "); ";
  if (!(max_cloud_age_s > 0.0) || !std::isfinite(max_cloud_age_s))
    why << ns << "max_cloud_age must be > 0 (got " << max_cloud_age_s << "); ";
  if (!(max_cloud_future_s >= 0.0) || !std::isfinite(max_cloud_future_s))
    why << ns << "max_cloud_future must be >= 0 (got " << max_cloud_future_s << "); ";
  if (!(free_bubble_radius >= 0.0) || !std::isfinite(free_bubble_radius))
    why << ns << "free_bubble_radius must be >= 0 (got " << free_bubble_radius << "); ";
  if (free_bubble_radius > 0.0 && odom_topic.empty()) why << ns << "odom_topic must be set for free_bubble_radius > 0; ";
  if (!(sensor_timeout_s > 0.0) || !std::isfinite(sensor_timeout_s))
    why << ns << "sensor_timeout must be > 0 (got " << sensor_timeout_s << "); ";
  if (shared_map_name.empty()) why << ns << "shared_map_name must not be empty; ";
  if (unknown_space != "free" && unknown_space != "occupied")
    why << ns << "unknown_space must be free or occupied (got '" << unknown_space << "'); ";
  SearchMethod m;
  if (!searchMethodFromString(search_method, &m))
    why << ns << "search_method must be jps, rrt_connect or informed_rrt_star (got '" << search_method << "'); ";
  const std::string c = corridor.validate();
  if (!c.empty()) why << ns << c;
  return why.str();
}

}  // namespace am_mapping
