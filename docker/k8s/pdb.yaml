# A node drain takes the replicas one at a time, each draining its requests in flight first.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: pushmog-server
  labels:
    app.kubernetes.io/name: pushmog-server
    app.kubernetes.io/part-of: pushmog
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: pushmog-server
