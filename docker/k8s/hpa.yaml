# Replicas by CPU: planning and perception are CPU-bound, and the service keeps no state, so a new
# replica takes a share of the traffic as soon as it is ready.
apiVersion: autoscaling/v2
kind: HorizontalPodAutoscaler
metadata:
  name: pushmog-server
  labels:
    app.kubernetes.io/name: pushmog-server
    app.kubernetes.io/part-of: pushmog
spec:
  scaleTargetRef:
    apiVersion: apps/v1
    kind: Deployment
    name: pushmog-server
  # Two, so that one pod lost (a node drained, a rollout) never leaves the service down.
  minReplicas: 2
  maxReplicas: 10
  metrics:
    - type: Resource
      resource:
        name: cpu
        target:
          type: Utilization
          averageUtilization: 70
