# The replicas behind one cluster address: http://pushmog-server (port 80) inside the cluster.
apiVersion: v1
kind: Service
metadata:
  name: pushmog-server
  labels:
    app.kubernetes.io/name: pushmog-server
    app.kubernetes.io/part-of: pushmog
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: pushmog-server
  ports:
    - name: http
      port: 80
      targetPort: http
