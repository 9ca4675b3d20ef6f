// The base class of ROSPlan's C++ action interfaces, for plp_rosplan's knowledge base and dispatchers.
//
// A subclass implements concreteCallback (true = the action succeeded); its main() constructs it and
// calls runActionInterface(). The base class answers the dispatches of one PDDL operator (private
// parameter pddl_action_name): feedback ACTION_ENABLED, the operator's at-start effects written to the
// knowledge base, concreteCallback, then on success the at-end effects and ACTION_SUCCEEDED_TO_GOAL_STATE,
// on failure ACTION_FAILED. Effects on sensed predicates are left to sensing. A "cancel_action" dispatch
// marks every running action of this interface cancelled: those end without feedback or end effects.
#ifndef KCL_action_interface
#define KCL_action_interface

// Code written for older Boost uses bind's _1, _2 unqualified; Debian's roscpp headers no longer bring
// them into the global namespace.
#ifndef BOOST_BIND_GLOBAL_PLACEHOLDERS
#define BOOST_BIND_GLOBAL_PLACEHOLDERS
#endif
#include <boost/bind.hpp>
#include <boost/tokenizer.hpp>

#include <map>
#include <string>

#include <ros/ros.h>

#include "diagnostic_msgs/KeyValue.h"
#include "rosplan_dispatch_msgs/ActionDispatch.h"
#include "rosplan_dispatch_msgs/ActionFeedback.h"
#include "rosplan_knowledge_msgs/DomainFormula.h"
#include "rosplan_knowledge_msgs/DomainOperator.h"
#include "rosplan_knowledge_msgs/GetDomainOperatorDetailsService.h"
#include "rosplan_knowledge_msgs/GetDomainPredicateDetailsService.h"
#include "rosplan_knowledge_msgs/KnowledgeItem.h"
#include "rosplan_knowledge_msgs/KnowledgeUpdateService.h"
#include "rosplan_knowledge_msgs/KnowledgeUpdateServiceArray.h"

namespace KCL_rosplan {

class RPActionInterface {
 public:
  // Connects to the knowledge base, then serves dispatches until ROS shuts down. Returns early (with an
  // error logged) when the knowledge base does not describe the operator or its predicates.
  void runActionInterface();

  void dispatchCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg);

  // Executes one dispatched action; returns true when it succeeded.
  virtual bool concreteCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg) = 0;

 protected:
  // The predicates the operator mentions, by name: their declared parameters key the facts written.
  std::map<std::string, rosplan_knowledge_msgs::DomainFormula> predicates;
  std::map<std::string, rosplan_knowledge_msgs::DomainFormula> sensed_predicates;

  // The operator's name and typed parameters, and its whole description.
  rosplan_knowledge_msgs::DomainFormula params;
  rosplan_knowledge_msgs::DomainOperator op;

  ros::Publisher pddl_action_parameters_pub;
  ros::Publisher action_feedback_pub;
  ros::ServiceClient update_knowledge_client;

  bool action_success;
  bool action_cancelled;
};

}  // namespace KCL_rosplan

#endif
