<?xml version="1.0" encoding="UTF-8"?>
<AdapterType Name="JOINT_PARAMS" Comment="One joint model by value, from Initialize (plug) to Kinematics or Dynamics (socket)">
	<Identification Standard="61499-1"/>
	<VersionInfo Organization="jointblocks" Version="1.0" Author="jointblocks" Date="2026-12-14"/>
	<InterfaceList>
		<EventInputs>
			<Event Name="ACK" Type="Event" Comment="the parameters are taken">
			</Event>
		</EventInputs>
		<EventOutputs>
			<Event Name="PARAMS" Type="Event" Comment="the joint model">
				<With Var="REVOLUTE"/>
				<With Var="BEFORE"/>
				<With Var="AFTER"/>
				<With Var="MASS"/>
				<With Var="COM"/>
				<With Var="INERTIA"/>
				<With Var="Q_MIN"/>
				<With Var="Q_MAX"/>
				<With Var="QD_MAX"/>
				<With Var="TAU_MAX"/>
			</Event>
		</EventOutputs>
		<OutputVars>
			<VarDeclaration Name="REVOLUTE" Type="BOOL" Comment="TRUE: revolute, FALSE: prismatic"/>
			<VarDeclaration Name="BEFORE" Type="POSE" Comment="constant frame before the joint motion: A(q) = BEFORE Z(q) AFTER"/>
			<VarDeclaration Name="AFTER" Type="POSE" Comment="constant frame after the joint motion"/>
			<VarDeclaration Name="MASS" Type="LREAL" Comment="mass of the link the joint moves, kg"/>
			<VarDeclaration Name="COM" Type="VEC3" Comment="centre of mass in the link frame F_i, m"/>
			<VarDeclaration Name="INERTIA" Type="MAT3" Comment="inertia about the centre of mass, axes of F_i, kg m2"/>
			<VarDeclaration Name="Q_MIN" Type="LREAL" Comment="lower position limit"/>
			<VarDeclaration Name="Q_MAX" Type="LREAL" Comment="upper position limit"/>
			<VarDeclaration Name="QD_MAX" Type="LREAL" Comment="rate limit"/>
			<VarDeclaration Name="TAU_MAX" Type="LREAL" Comment="effort limit"/>
		</OutputVars>
	</InterfaceList>
</AdapterType>
