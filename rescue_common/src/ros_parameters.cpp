#include "rescue_common/ros_parameters.h"

#include <ros/param.h>

namespace rescue_common {

const std::set<std::string>& rosCommonKeys() {
  static const std::set<std::string> keys{"tf_prefix", "diagnostic_period"};
  return keys;
}

ParameterValue fromXmlRpc(const XmlRpc::XmlRpcValue& v) {
  XmlRpc::XmlRpcValue& x = const_cast<XmlRpc::XmlRpcValue&>(v);
  switch (x.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean: return ParameterValue::of(static_cast<bool>(x));
    case XmlRpc::XmlRpcValue::TypeInt: return ParameterValue::of(static_cast<int>(x));
    case XmlRpc::XmlRpcValue::TypeDouble: return ParameterValue::of(static_cast<double>(x));
    case XmlRpc::XmlRpcValue::TypeString: return ParameterValue::of(static_cast<std::string>(x));
    case XmlRpc::XmlRpcValue::TypeArray: {
      bool numbers = true, strings = true;
      for (int i = 0; i < x.size(); ++i) {
        const auto t = x[i].getType();
        numbers = numbers && (t == XmlRpc::XmlRpcValue::TypeInt || t == XmlRpc::XmlRpcValue::TypeDouble);
        strings = strings && t == XmlRpc::XmlRpcValue::TypeString;
      }
      // An empty list is either; which one the key wants decides (ParameterDeclaration::check).
      if (numbers && x.size() > 0) {
        std::vector<double> out;
        for (int i = 0; i < x.size(); ++i)
          out.push_back(x[i].getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<double>(static_cast<int>(x[i]))
                                                                       : static_cast<double>(x[i]));
        return ParameterValue::of(out);
      }
      if (strings) {
        std::vector<std::string> out;
        for (int i = 0; i < x.size(); ++i) out.push_back(static_cast<std::string>(x[i]));
        ParameterValue p = ParameterValue::of(out);
        return p;
      }
      return ParameterValue();
    }
    default: return ParameterValue();
  }
}

std::map<std::string, ParameterValue> privateParameters(const ros::NodeHandle& pnh) {
  std::vector<std::string> all;
  ros::param::getParamNames(all);
  const std::string ns = pnh.getNamespace() + "/";
  std::map<std::string, ParameterValue> out;
  for (const std::string& name : all) {
    if (name.compare(0, ns.size(), ns) != 0) continue;
    const std::string key = name.substr(ns.size(), name.find('/', ns.size()) - ns.size());
    if (key.empty() || out.count(key)) continue;
    XmlRpc::XmlRpcValue v;
    out[key] = pnh.getParam(key, v) ? fromXmlRpc(v) : ParameterValue();
  }
  return out;
}

}  // namespace rescue_common
