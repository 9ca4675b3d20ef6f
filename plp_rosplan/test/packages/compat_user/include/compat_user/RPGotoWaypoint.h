#include <ros/ros.h>
#include <vector>
#include <std_msgs/String.h>

#include "rosplan_action_interface/RPActionInterface.h"

#ifndef KCL_gotowaypoint
#define KCL_gotowaypoint

/**
 * Drives the robot to a waypoint (here: waits, and tells the world where it went).
 */
namespace KCL_rosplan {

	class RPGotoWaypoint: public RPActionInterface
	{

	private:
		ros::Publisher arrived_pub;
		ros::Subscriber stop_sub;
		double drive_time;
		bool stopped;
		void stopCallback(const std_msgs::String::ConstPtr& msg);

	public:

		/* constructor */
		RPGotoWaypoint(ros::NodeHandle &nh);

		/* listen to and process action_dispatch topic */
		bool concreteCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg);
	};
}
#endif
