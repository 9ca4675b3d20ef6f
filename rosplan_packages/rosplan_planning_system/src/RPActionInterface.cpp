#include "rosplan_action_interface/RPActionInterface.h"

#include <set>
#include <sstream>
#include <vector>

namespace KCL_rosplan {

namespace {

typedef rosplan_knowledge_msgs::DomainFormula Formula;
typedef std::vector<Formula> Formulas;

const double kServiceWait = 20.0;  // seconds the interface waits for each knowledge-base service

bool isComparison(const std::string& name) {
  return name == "=" || name == ">" || name == "<" || name == ">=" || name == "<=";
}

void collectNames(const Formulas& atoms, std::set<std::string>& names) {
  for (size_t i = 0; i < atoms.size(); ++i) {
    if (!isComparison(atoms[i].name)) names.insert(atoms[i].name);
  }
}

std::string knowledgeBaseService(const std::string& knowledge_base, const std::string& service) {
  std::string base = knowledge_base;
  while (!base.empty() && base[0] == '/') base.erase(0, 1);
  return "/" + base + "/" + service;
}

// The value of an effect argument: the dispatched object of an operator parameter; an argument that is
// no parameter of the operator is a domain constant and stands for itself.
std::string argumentValue(const std::string& key, const std::map<std::string, std::string>& bound) {
  std::map<std::string, std::string>::const_iterator found = bound.find(key);
  return found == bound.end() ? key : found->second;
}

}  // namespace

void RPActionInterface::runActionInterface() {
  ros::NodeHandle nh("~");
  action_success = false;
  action_cancelled = false;

  std::string knowledge_base = "knowledge_base";
  nh.getParam("pddl_action_name", params.name);
  nh.getParam("knowledge_base", knowledge_base);
  std::string feedback_topic = "default_feedback_topic";
  std::string dispatch_topic = "default_dispatch_topic";
  nh.getParam("action_feedback_topic", feedback_topic);
  nh.getParam("action_dispatch_topic", dispatch_topic);

  const std::string operator_service = knowledgeBaseService(knowledge_base, "domain/operator_details");
  ros::service::waitForService(operator_service, ros::Duration(kServiceWait));
  ros::ServiceClient operator_client =
      nh.serviceClient<rosplan_knowledge_msgs::GetDomainOperatorDetailsService>(operator_service);
  rosplan_knowledge_msgs::GetDomainOperatorDetailsService operator_call;
  operator_call.request.name = params.name;
  if (!operator_client.call(operator_call)) {
    ROS_ERROR("KCL: (%s) could not get the details of operator '%s' from %s: is ~pddl_action_name an "
              "operator of the domain, and is the knowledge base running?",
              ros::this_node::getName().c_str(), params.name.c_str(), operator_service.c_str());
    return;
  }
  op = operator_call.response.op;
  params = op.formula;

  std::set<std::string> names;
  collectNames(op.at_start_add_effects, names);
  collectNames(op.at_start_del_effects, names);
  collectNames(op.at_end_add_effects, names);
  collectNames(op.at_end_del_effects, names);
  collectNames(op.at_start_simple_condition, names);
  collectNames(op.over_all_simple_condition, names);
  collectNames(op.at_end_simple_condition, names);
  collectNames(op.at_start_neg_condition, names);
  collectNames(op.over_all_neg_condition, names);
  collectNames(op.at_end_neg_condition, names);

  const std::string predicate_service = knowledgeBaseService(knowledge_base, "domain/predicate_details");
  ros::service::waitForService(predicate_service, ros::Duration(kServiceWait));
  ros::ServiceClient predicate_client =
      nh.serviceClient<rosplan_knowledge_msgs::GetDomainPredicateDetailsService>(predicate_service);
  for (std::set<std::string>::const_iterator name = names.begin(); name != names.end(); ++name) {
    rosplan_knowledge_msgs::GetDomainPredicateDetailsService predicate_call;
    predicate_call.request.name = *name;
    if (!predicate_client.call(predicate_call)) {
      ROS_ERROR("KCL: (%s) could not get the details of predicate '%s' from %s",
                ros::this_node::getName().c_str(), name->c_str(), predicate_service.c_str());
      return;
    }
    if (predicate_call.response.is_sensed) {
      sensed_predicates[*name] = predicate_call.response.predicate;
    } else {
      predicates[*name] = predicate_call.response.predicate;
    }
  }

  pddl_action_parameters_pub =
      nh.advertise<Formula>(knowledgeBaseService(knowledge_base, "pddl_action_parameters"), 10, true);
  action_feedback_pub = nh.advertise<rosplan_dispatch_msgs::ActionFeedback>(feedback_topic, 10, true);
  update_knowledge_client = nh.serviceClient<rosplan_knowledge_msgs::KnowledgeUpdateServiceArray>(
      knowledgeBaseService(knowledge_base, "update_array"));

  ros::SubscribeOptions options;
  options.init<rosplan_dispatch_msgs::ActionDispatch>(
      dispatch_topic, 1000, boost::bind(&RPActionInterface::dispatchCallback, this, boost::placeholders::_1));
  options.allow_concurrent_callbacks = true;
  ros::Subscriber dispatch_sub = nh.subscribe(options);
  ros::AsyncSpinner spinner(4);
  spinner.start();

  ROS_INFO("KCL: (%s) Ready to receive", params.name.c_str());
  ros::Rate once_a_second(1.0);
  while (ros::ok()) {
    pddl_action_parameters_pub.publish(params);
    once_a_second.sleep();
  }
}

namespace {

// One update_array call: the deletes, then the adds, of the non-sensed atoms, as facts keyed by the
// predicates' declared parameter names.
void applyEffects(const Formulas& deletes, const Formulas& adds,
                  const std::map<std::string, Formula>& predicates,
                  const std::map<std::string, std::string>& bound, ros::ServiceClient& client,
                  const std::string& action) {
  rosplan_knowledge_msgs::KnowledgeUpdateServiceArray update;
  const Formulas* lists[2] = {&deletes, &adds};
  const unsigned char kinds[2] = {
      rosplan_knowledge_msgs::KnowledgeUpdateServiceArray::Request::REMOVE_KNOWLEDGE,
      rosplan_knowledge_msgs::KnowledgeUpdateServiceArray::Request::ADD_KNOWLEDGE};
  for (int list = 0; list < 2; ++list) {
    for (size_t i = 0; i < lists[list]->size(); ++i) {
      const Formula& atom = (*lists[list])[i];
      std::map<std::string, Formula>::const_iterator predicate = predicates.find(atom.name);
      if (predicate == predicates.end()) continue;  // sensed: its value comes from sensing
      rosplan_knowledge_msgs::KnowledgeItem item;
      item.knowledge_type = rosplan_knowledge_msgs::KnowledgeItem::FACT;
      item.attribute_name = atom.name;
      for (size_t j = 0; j < atom.typed_parameters.size(); ++j) {
        diagnostic_msgs::KeyValue pair;
        const std::vector<diagnostic_msgs::KeyValue>& labels = predicate->second.typed_parameters;
        pair.key = j < labels.size() ? labels[j].key : atom.typed_parameters[j].key;
        pair.value = argumentValue(atom.typed_parameters[j].key, bound);
        item.values.push_back(pair);
      }
      update.request.update_type.push_back(kinds[list]);
      update.request.knowledge.push_back(item);
    }
  }
  if (update.request.knowledge.empty()) return;
  if (!client.call(update) || !update.response.success) {
    ROS_ERROR("KCL: (%s) the knowledge base did not take the effects of the action", action.c_str());
  }
}

void sendFeedback(ros::Publisher& publisher, int action_id, int status) {
  rosplan_dispatch_msgs::ActionFeedback feedback;
  feedback.action_id = action_id;
  feedback.status = status;
  publisher.publish(feedback);
}

}  // namespace

void RPActionInterface::dispatchCallback(const rosplan_dispatch_msgs::ActionDispatch::ConstPtr& msg) {
  if (msg->name == "cancel_action") {
    action_cancelled = true;
    return;
  }
  if (msg->name != params.name) return;
  action_cancelled = false;

  std::map<std::string, std::string> bound;
  for (size_t i = 0; i < params.typed_parameters.size(); ++i) {
    const std::string& key = params.typed_parameters[i].key;
    bool found = false;
    for (size_t j = 0; j < msg->parameters.size(); ++j) {
      if (msg->parameters[j].key == key) {
        bound[key] = msg->parameters[j].value;
        found = true;
        break;
      }
    }
    if (!found) {
      ROS_INFO("KCL: (%s) aborting action dispatch %d: malformed parameters (no value for '%s')",
               params.name.c_str(), msg->action_id, key.c_str());
      return;
    }
  }

  ROS_INFO("KCL: (%s) action %d received", params.name.c_str(), msg->action_id);
  sendFeedback(action_feedback_pub, msg->action_id,
               rosplan_dispatch_msgs::ActionFeedback::ACTION_ENABLED);
  applyEffects(op.at_start_del_effects, op.at_start_add_effects, predicates, bound,
               update_knowledge_client, params.name);

  // Concurrent actions share the member (subclasses may read it); this action goes by its own result.
  const bool succeeded = concreteCallback(msg);
  action_success = succeeded;
  ros::spinOnce();
  if (action_cancelled) {
    ROS_INFO("KCL: (%s) action %d was cancelled", params.name.c_str(), msg->action_id);
    return;
  }

  if (succeeded) {
    applyEffects(op.at_end_del_effects, op.at_end_add_effects, predicates, bound,
                 update_knowledge_client, params.name);
    ROS_INFO("KCL: (%s) action %d achieved", params.name.c_str(), msg->action_id);
    sendFeedback(action_feedback_pub, msg->action_id,
                 rosplan_dispatch_msgs::ActionFeedback::ACTION_SUCCEEDED_TO_GOAL_STATE);
  } else {
    ROS_INFO("KCL: (%s) action %d failed", params.name.c_str(), msg->action_id);
    sendFeedback(action_feedback_pub, msg->action_id, rosplan_dispatch_msgs::ActionFeedback::ACTION_FAILED);
  }
}

}  // namespace KCL_rosplan
