#include "perception/object_db.hpp"

namespace ersa::perception {

const ObjectClassInfo* ObjectDatabase::find(const std::string& name) const {
  for (const auto& c : classes)
    if (c.name == name) return &c;
  return nullptr;
}

ObjectDatabase study_object_database() {
  ObjectDatabase db;
  db.classes.push_back({"dip", ObjectShape::Cylinder, {0.04, 0.04, 0.06}, {0.85, 0.10, 0.10}, 0.0});
  db.classes.push_back({"place", ObjectShape::Box, {0.04, 0.04, 0.04}, {0.10, 0.20, 0.90}, 1.5707963267948966});
  return db;
}

}  // namespace ersa::perception
