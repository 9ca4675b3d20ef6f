#include <ros/ros.h>
#include "rosplan_action_interface/RPActionInterface.h"

namespace KCL_rosplan {

	class RPPickParcel: public RPActionInterface
	{
	public:
		RPPickParcel(ros::NodeHandle &nh) {}

		bool concreteCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg) {
			ROS_INFO("KCL: (%s) picking up %s", params.name.c_str(), msg->parameters[1].value.c_str());
			ros::Duration(0.1).sleep();
			return true;
		}
	};
}

int main(int argc, char **argv) {
	ros::init(argc, argv, "rosplan_interface_pick_parcel", ros::init_options::AnonymousName);
	ros::NodeHandle nh("~");
	KCL_rosplan::RPPickParcel rppp(nh);
	rppp.runActionInterface();
	return 0;
}
