#include "compat_user/RPGotoWaypoint.h"

/* The implementation of RPGotoWaypoint.h */
namespace KCL_rosplan {

	/* constructor */
	RPGotoWaypoint::RPGotoWaypoint(ros::NodeHandle &nh) : stopped(false) {
		nh.param("drive_time", drive_time, 0.2);
		arrived_pub = nh.advertise<std_msgs::String>("/compat_test/arrived", 10, true);
		stop_sub = nh.subscribe<std_msgs::String>("/compat_test/emergency_stop", 1, boost::bind(&RPGotoWaypoint::stopCallback, this, _1));
	}

	void RPGotoWaypoint::stopCallback(const std_msgs::String::ConstPtr& msg) {
		stopped = true;
	}

	/* action dispatch callback */
	bool RPGotoWaypoint::concreteCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg) {

		std::string wpID;
		bool found = false;
		for(size_t i=0; i<msg->parameters.size(); i++) {
			if(0==msg->parameters[i].key.compare("to")) {
				wpID = msg->parameters[i].value;
				found = true;
			}
		}
		if(!found) {
			ROS_INFO("KCL: (%s) aborting action dispatch; PDDL action missing required parameter ?to", params.name.c_str());
			return false;
		}

		ros::Duration(drive_time).sleep();
		if(stopped) return false;

		std_msgs::String arrived;
		arrived.data = wpID;
		arrived_pub.publish(arrived);
		ROS_INFO("KCL: (%s) arrived at %s", params.name.c_str(), wpID.c_str());
		return true;
	}
} // close namespace

	/*-------------*/
	/* Main method */
	/*-------------*/

	int main(int argc, char **argv) {

		ros::init(argc, argv, "rosplan_interface_goto_waypoint", ros::init_options::AnonymousName);
		ros::NodeHandle nh("~");

		// create PDDL action subscriber
		KCL_rosplan::RPGotoWaypoint rpgw(nh);

		rpgw.runActionInterface();

		return 0;
	}
