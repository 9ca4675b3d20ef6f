"""What every planning node shares: ROSPlan's private naming, parameters and the KB client."""

from __future__ import annotations

import threading
from typing import Any

import rospy

# ROSPlan's C++ nodes default to this KB name; every launch file passes rosplan_knowledge_base.
DEFAULT_KNOWLEDGE_BASE = "knowledge_base"
_SERVICE_WAIT = 20.0  # seconds, as ROSPlan's action interface waits for the KB


def private_name(name: str) -> str:
    """A relative name resolved under the node, as a C++ ``NodeHandle("~")`` does; absolute ones stay."""
    return name if name.startswith("/") else rospy.resolve_name("~" + name)


def param(name: str, default: Any) -> Any:
    return rospy.get_param("~" + name, default)


class KnowledgeBaseError(RuntimeError):
    """A KB service that is missing or refused the call."""


class KnowledgeBaseClient:
    """Persistent proxies to ``/<kb>/<service>`` (a service call per action must stay cheap)."""

    def __init__(self, name: str):
        self.name = name.strip("/")
        self._proxies: dict[str, rospy.ServiceProxy] = {}
        self._lock = threading.Lock()

    def service_name(self, service: str) -> str:
        return f"/{self.name}/{service}"

    def wait(self, service: str, timeout: float = _SERVICE_WAIT) -> None:
        try:
            rospy.wait_for_service(self.service_name(service), timeout)
        except rospy.ROSException as error:
            raise KnowledgeBaseError(
                f"{self.service_name(service)} is not available after {timeout:g} s: is "
                f"the knowledge base '{self.name}' running? ({error})"
            ) from error

    def call(self, service: str, service_type, *args, **kwargs):
        """Calls the service; one retry with a fresh connection if the KB was restarted."""
        try:
            return self._proxy(service, service_type)(*args, **kwargs)
        except (rospy.ServiceException, rospy.ROSException) as error:
            self._forget(service)
            if not _connection_problem(error):
                raise KnowledgeBaseError(f"{self.service_name(service)} failed: {error}") from error
        try:
            return self._proxy(service, service_type)(*args, **kwargs)
        except (rospy.ServiceException, rospy.ROSException) as error:
            self._forget(service)
            raise KnowledgeBaseError(f"{self.service_name(service)} failed: {error}") from error

    def _forget(self, service: str) -> None:
        with self._lock:
            proxy = self._proxies.pop(service, None)
        if proxy is not None:
            proxy.close()

    def _proxy(self, service: str, service_type) -> rospy.ServiceProxy:
        with self._lock:
            proxy = self._proxies.get(service)
        if proxy is None:
            # a node may be asked before the KB has finished loading its domain: wait for it once
            self.wait(service)
            proxy = rospy.ServiceProxy(self.service_name(service), service_type, persistent=True)
            with self._lock:
                self._proxies[service] = proxy
        return proxy


def _connection_problem(error: Exception) -> bool:
    text = str(error).lower()
    return "connection" in text or "unable to communicate" in text or "does not exist" in text


def fail_service(message: str):
    """Makes a rospy service handler fail the call (ROSPlan's "return false"), after logging why."""
    rospy.logerr(message)
    raise rospy.ServiceException(message)
